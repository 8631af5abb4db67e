// Place index on synthetic descriptors: a route of places that each see a sliding window of
// landmarks, every view with its own bit noise. Revisits find their place, unseen places find
// nothing, removal and compaction behave, answers repeat exactly.
#include "slam/place/place_index.h"
#include "slam/place/temporal_consistency.h"

#include <gtest/gtest.h>

#include <random>

#include "slam/util/error.h"

namespace abslam::place {
namespace {

constexpr int kLandmarks = 40000, kPerPlace = 800, kStride = 60;

class World {
 public:
  explicit World(uint64_t seed) : rng_(seed), landmarks_(kLandmarks, 32, CV_8U) {
    for (int i = 0; i < kLandmarks; ++i) {
      for (int b = 0; b < 32; ++b) landmarks_.at<uint8_t>(i, b) = static_cast<uint8_t>(rng_());
    }
  }
  // What place k sees: landmarks [k*stride, k*stride + per_place), each with `flips` bits
  // flipped at random (another view, another descriptor).
  cv::Mat View(int k, int flips) {
    cv::Mat out(kPerPlace, 32, CV_8U);
    for (int i = 0; i < kPerPlace; ++i) {
      landmarks_.row((k * kStride + i) % kLandmarks).copyTo(out.row(i));
      for (int f = 0; f < flips; ++f) {
        const int bit = static_cast<int>(rng_() % 256);
        out.at<uint8_t>(i, bit / 8) ^= static_cast<uint8_t>(1u << (bit % 8));
      }
    }
    return out;
  }
  cv::Mat Random(int n) {
    cv::Mat out(n, 32, CV_8U);
    for (int i = 0; i < n; ++i) {
      for (int b = 0; b < 32; ++b) out.at<uint8_t>(i, b) = static_cast<uint8_t>(rng_());
    }
    return out;
  }

 private:
  std::mt19937_64 rng_;
  cv::Mat landmarks_;
};

TEST(PlaceIndex, RevisitsFindTheirPlace) {
  World world(7);
  PlaceIndex index;
  for (int k = 0; k < 200; ++k) index.Add({0, uint64_t(k)}, world.View(k, 10));
  EXPECT_EQ(index.stats().places, 200);
  int hits = 0;
  for (int k = 5; k < 200; k += 10) {
    const auto c = index.Query(world.View(k, 10), 3);
    ASSERT_FALSE(c.empty());
    hits += c[0].id.keyframe == uint64_t(k);
    EXPECT_LE(std::abs(int(c[0].id.keyframe) - k), 1) << "revisit of " << k;
  }
  EXPECT_GE(hits, 18);  // of 20
}

TEST(PlaceIndex, UnseenPlacesGetNoStrongCandidate) {
  World world(8);
  PlaceIndex index;
  for (int k = 0; k < 100; ++k) index.Add({0, uint64_t(k)}, world.View(k, 10));
  const double revisit = index.Query(world.View(50, 10), 1).at(0).score;
  for (int q = 0; q < 10; ++q) {
    const auto c = index.Query(world.Random(kPerPlace), 1);
    if (!c.empty()) {
      EXPECT_LT(c[0].score, 0.01 * revisit);
    }
  }
}

TEST(PlaceIndex, AcceptFilterAndRemoval) {
  World world(9);
  PlaceIndex index;
  for (int k = 0; k < 50; ++k) index.Add({k < 25 ? 0 : 1, uint64_t(k)}, world.View(k, 8));
  const cv::Mat q = world.View(30, 8);
  // Only map 0 allowed: place 30 (map 1) cannot be the answer.
  const auto only0 = index.Query(q, 5, 1, [](const PlaceId& id) { return id.map == 0; });
  for (const auto& c : only0) EXPECT_EQ(c.id.map, 0);
  index.RemoveMap(1);
  EXPECT_EQ(index.stats().places, 25);
  EXPECT_FALSE(index.Contains({1, 30}));
  for (const auto& c : index.Query(q, 5)) EXPECT_EQ(c.id.map, 0);
}

TEST(PlaceIndex, CompactionKeepsAnswersAndQueriesRepeat) {
  World world(10);
  PlaceIndex a, b;
  std::vector<cv::Mat> views;
  for (int k = 0; k < 120; ++k) views.push_back(world.View(k, 10));
  for (int k = 0; k < 120; ++k) a.Add({0, uint64_t(k)}, views[k]);
  for (int k = 0; k < 120; ++k) b.Add({0, uint64_t(k)}, views[k]);
  // b loses its first 80 places (compaction runs), a loses the same without caring.
  for (int k = 0; k < 80; ++k) b.Remove({0, uint64_t(k)});
  for (int k = 0; k < 80; ++k) a.Remove({0, uint64_t(k)});
  const cv::Mat q = world.View(100, 10);
  const auto ra = a.Query(q, 5), rb = b.Query(q, 5), rb2 = b.Query(q, 5);
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].id, rb[i].id);
    EXPECT_EQ(ra[i].score, rb[i].score);
    EXPECT_EQ(rb[i].score, rb2[i].score);
  }
  EXPECT_EQ(ra.at(0).id.keyframe, 100u);
}

TEST(PlaceIndex, RejectsBadInput) {
  EXPECT_THROW(PlaceIndex(PlaceIndexOptions{4, 30}), InputError);
  PlaceIndex index;
  EXPECT_THROW(index.Add({0, 1}, cv::Mat(10, 16, CV_8U)), InputError);
  EXPECT_THROW(index.Query(cv::Mat(10, 32, CV_32F), 1), InputError);
  EXPECT_TRUE(index.Query(cv::Mat(10, 32, CV_8U, cv::Scalar(0)), 3).empty());
}

}  // namespace
}  // namespace abslam::place

namespace abslam::place {
namespace {

TEST(TemporalConsistency, NeedsThreeNeighbouringMatches) {
  TemporalConsistency chain;
  EXPECT_FALSE(chain.Add(PlaceId{0, 10}));
  EXPECT_FALSE(chain.Add(PlaceId{0, 12}));
  EXPECT_TRUE(chain.Add(PlaceId{0, 13}));
  // Scattered matches (look-alikes) never reach three.
  EXPECT_FALSE(chain.Add(PlaceId{0, 40}));
  EXPECT_FALSE(chain.Add(PlaceId{0, 5}));
  EXPECT_FALSE(chain.Add(PlaceId{0, 70}));
  EXPECT_FALSE(chain.Add(PlaceId{1, 71}));  // another map breaks the chain
  EXPECT_EQ(chain.chain(), 1);
  // One miss is tolerated, two drop the chain.
  EXPECT_FALSE(chain.Add(PlaceId{1, 72}));
  EXPECT_FALSE(chain.Add(std::nullopt));
  EXPECT_TRUE(chain.Add(PlaceId{1, 74}));
  EXPECT_FALSE(chain.Add(PlaceId{1, 80}));
  EXPECT_FALSE(chain.Add(std::nullopt));
  EXPECT_FALSE(chain.Add(std::nullopt));
  EXPECT_EQ(chain.chain(), 0);
}

}  // namespace
}  // namespace abslam::place
