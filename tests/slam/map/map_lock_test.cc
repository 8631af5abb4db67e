// The map's lock hand-over: a tracking thread that waits for the map gets it at the mapping
// thread's next yield point, and the mapping thread does not go on while tracking holds it; with
// nobody waiting a yield keeps the mutex.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "slam/map/map.h"

namespace abslam {
namespace {

TEST(MapLock, TrackingWaitsForOneUnitOfMappingWork) {
  const Map map(1);
  constexpr int kUnits = 40;
  std::atomic<int> done{0};
  std::atomic<bool> tracking_holds{false};
  std::atomic<int> ran_while_tracking_held{0};
  std::thread mapping([&] {
    std::unique_lock<std::mutex> lock(map.mutex());
    for (int u = 0; u < kUnits; ++u) {
      if (tracking_holds) ++ran_while_tracking_held;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // one unit of work
      ++done;
      map.YieldToTracking();
      EXPECT_TRUE(lock.owns_lock());
    }
  });
  while (done < 2) std::this_thread::yield();
  const int requested = done;
  int at = 0;
  {
    const std::unique_lock<std::mutex> lock = map.LockForTracking();
    at = done;
    tracking_holds = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    tracking_holds = false;
  }
  mapping.join();
  // Without the hand-over the tracker would get the map only after all kUnits units.
  EXPECT_LE(at, requested + 2);
  EXPECT_LT(at, kUnits);
  EXPECT_EQ(ran_while_tracking_held, 0);
  EXPECT_EQ(done, kUnits);
}

TEST(MapLock, YieldWithoutWaitersKeepsTheMutex) {
  const Map map(1);
  std::unique_lock<std::mutex> lock(map.mutex());
  map.YieldToTracking();
  bool other_got_it = true;
  std::thread other([&] {
    other_got_it = map.mutex().try_lock();
    if (other_got_it) map.mutex().unlock();
  });
  other.join();
  EXPECT_FALSE(other_got_it);
  EXPECT_TRUE(lock.owns_lock());
}

}  // namespace
}  // namespace abslam
