#include "slam/loop/path_distance.h"

#include <gtest/gtest.h>

namespace abslam::loop {
namespace {

TEST(PathDistance, WithoutLinksIsThePathBetween) {
  EXPECT_DOUBLE_EQ(PathDistance(5.0, 65.0, {}), 60.0);
  EXPECT_DOUBLE_EQ(PathDistance(65.0, 5.0, {}), 60.0);
}

TEST(PathDistance, AClosedLoopShortensASecondLap) {
  // A 640 m lap closed at 570 m on the start (1 m): a keyframe at 640 m and one at 5 m are
  // 70 + 4 m apart through the loop, not 635 m.
  EXPECT_DOUBLE_EQ(PathDistance(5.0, 640.0, {{570.0, 1.0}}), 74.0);
  // A link that does not help is not taken.
  EXPECT_DOUBLE_EQ(PathDistance(5.0, 20.0, {{570.0, 1.0}}), 15.0);
}

TEST(PathDistance, ChainsLinks) {
  // 0 -> 100 -(link)-> 300 -> 310 -(link)-> 500 -> 505: 100 + 10 + 5.
  EXPECT_DOUBLE_EQ(PathDistance(0.0, 505.0, {{300.0, 100.0}, {310.0, 500.0}}), 115.0);
}

}  // namespace
}  // namespace abslam::loop
