// Map merging on synthetic maps: Map::Absorb moves a map's keyframes and points exactly by a
// given similarity, and the loop stage welds an older map, found again from a second map of the
// same place, into the second one with the relative Sim(3) the ground truth gives; a place
// verified with too few inliers changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tests/slam/loop/corridor.h"

namespace abslam::loop {
namespace {

using testing_world::kFrameNs;
using testing_world::World;

// A longer corridor than the tracking tests' world, seen to 20 m: each keyframe sees a part of
// it, as in a real route, so place recognition's idf weights tell the places apart.
World MakeCorridor(uint32_t seed) { return testing_world::MakeWorld(seed, 8000, 70.0); }

// The camera at frame k: 0.5 m per frame along z with a gentle yaw.
Rigid3d CorridorPose(int k) {
  const double yaw = 0.004 * k;
  const Eigen::Matrix3d r_wc = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d c(0.6 * std::sin(0.05 * k), 0.0, 0.5 * k);
  return Rigid3d(r_wc, c).Inverse();
}

// Frames [first, last) of the corridor into a new map of `atlas` (testing_corridor::BuildMap).
Map* BuildMap(const World& world, Atlas* atlas, int first, int last, uint32_t seed,
              LoopCloser* closer, std::map<const KeyFrame*, int>* frame_of = nullptr) {
  return testing_corridor::BuildMap(world, CorridorPose, atlas, first, last, seed, closer,
                                    frame_of);
}

// Umeyama similarity est_from_gt over matched camera centres; returns the RMS residual.
double AlignCentres(const std::vector<Eigen::Vector3d>& gt, const std::vector<Eigen::Vector3d>& est,
                    Sim3d* est_from_gt) {
  const int n = static_cast<int>(gt.size());
  Eigen::Matrix3Xd a(3, n), b(3, n);
  for (int i = 0; i < n; ++i) {
    a.col(i) = gt[i];
    b.col(i) = est[i];
  }
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, true);
  const double s = m.topLeftCorner<3, 3>().col(0).norm();
  *est_from_gt =
      Sim3d(s, Eigen::Quaterniond(m.topLeftCorner<3, 3>() / s), m.topRightCorner<3, 1>());
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += ((*est_from_gt) * gt[i] - est[i]).squaredNorm();
  return std::sqrt(sum / n);
}

// Keyframe centres of `map` against the ground truth of the frames they were made from.
double AlignMap(const Map& map, const std::map<const KeyFrame*, int>& frame_of,
                Sim3d* map_from_gt) {
  std::vector<Eigen::Vector3d> gt, est;
  for (KeyFrame* kf : map.KeyFrames()) {
    gt.push_back(CorridorPose(frame_of.at(kf)).Inverse().translation);
    est.push_back(kf->CameraCenter());
  }
  return AlignCentres(gt, est, map_from_gt);
}

TEST(MapAbsorb, MovesEveryKeyFrameAndPointByTheSimilarityAndKeepsIdsUnique) {
  const World world = MakeCorridor(11);
  Atlas atlas;
  LoopCloserOptions off;
  off.enable = false;
  LoopCloser closer(off);
  Map* a = BuildMap(world, &atlas, 0, 20, 1, &closer);
  Map* b = BuildMap(world, &atlas, 40, 60, 2, &closer);
  ASSERT_GE(a->NumKeyFrames(), 3);
  ASSERT_GE(b->NumKeyFrames(), 3);
  const int na = a->NumKeyFrames(), nb = b->NumKeyFrames();
  const int pa = a->NumMapPoints(), pb = b->NumMapPoints();
  std::vector<Eigen::Vector3d> centres, positions;
  for (KeyFrame* kf : a->KeyFrames()) centres.push_back(kf->CameraCenter());
  for (MapPoint* p : a->MapPoints()) positions.push_back(p->position());
  const Sim3d b_from_a(
      2.5, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(4, -1, 7));
  b->Absorb(a, b_from_a);
  EXPECT_EQ(a->NumKeyFrames(), 0);
  EXPECT_TRUE(a->discarded());
  EXPECT_EQ(a->merged_into(), b);
  EXPECT_DOUBLE_EQ(a->merged_scale(), 2.5);
  ASSERT_EQ(b->NumKeyFrames(), na + nb);
  EXPECT_EQ(b->NumMapPoints(), pa + pb);
  // a's keyframes follow b's, in their old order, with a's poses moved by the similarity.
  const std::vector<KeyFrame*> kfs = b->KeyFrames();
  for (int i = 0; i < na; ++i) {
    KeyFrame* kf = kfs[nb + i];
    EXPECT_EQ(kf->map(), b);
    EXPECT_LT((kf->CameraCenter() - b_from_a * centres[i]).norm(), 1e-9);
  }
  std::set<EntityId> ids;
  for (KeyFrame* kf : kfs) ids.insert(kf->id());
  EXPECT_EQ(static_cast<int>(ids.size()), na + nb);
  const std::vector<MapPoint*> points = b->MapPoints();
  for (int i = 0; i < pa; ++i) {
    EXPECT_EQ(points[pb + i]->map(), b);
    EXPECT_LT((points[pb + i]->position() - b_from_a * positions[i]).norm(), 1e-9);
  }
  // Keyframes created afterwards take fresh ids.
  EXPECT_GT(b->max_kf_id(), kfs.back()->id() - 1);
}

class MergeOfTwoSyntheticMaps : public ::testing::Test {
 protected:
  // Map A over frames 0-39, then map B (its own origin and scale) over frames 25-64: B passes
  // through A's last third.
  // Mapping culls most keyframes of this redundant world (4 stay): detection starts at 3.
  void Build(LoopCloserOptions options) {
    options.min_map_keyframes = 3;
    closer_ = std::make_unique<LoopCloser>(options);
    a_ = BuildMap(world_, &atlas_, 0, 40, 1, closer_.get(), &frames_a_);
    align_a_ = AlignMap(*a_, frames_a_, &a_from_gt_);
    kfs_a_ = a_->NumKeyFrames();
    b_ = BuildMap(world_, &atlas_, 25, 65, 2, closer_.get(), &frames_b_);
    // B's similarity to the truth, from B's own keyframes at the end.
    std::vector<Eigen::Vector3d> gt, est;
    for (KeyFrame* kf : b_->KeyFrames()) {
      if (!frames_b_.count(kf)) continue;
      gt.push_back(CorridorPose(frames_b_.at(kf)).Inverse().translation);
      est.push_back(kf->CameraCenter());
    }
    align_b_ = AlignCentres(gt, est, &b_from_gt_);
  }

  World world_ = MakeCorridor(5);
  Atlas atlas_;
  std::unique_ptr<LoopCloser> closer_;
  Map *a_ = nullptr, *b_ = nullptr;
  std::map<const KeyFrame*, int> frames_a_, frames_b_;
  Sim3d a_from_gt_, b_from_gt_;
  double align_a_ = 0, align_b_ = 0;
  int kfs_a_ = 0;  // A's keyframes before B was built
};

TEST_F(MergeOfTwoSyntheticMaps, WeldsTheOlderMapWithTheKnownRelativeSimilarity) {
  Build(LoopCloserOptions{});
  ASSERT_EQ(closer_->merges().size(), 1u);
  const MergeEvent& m = closer_->merges()[0];
  EXPECT_EQ(m.map, a_->id());
  EXPECT_EQ(m.into_map, b_->id());
  EXPECT_TRUE(closer_->loops().empty());
  // Each map alone is exact up to its similarity (noise 0.3 px).
  const double path_a = 0.5 * 39 * a_from_gt_.scale;
  EXPECT_LT(align_a_, 0.01 * path_a);
  // The known relative similarity B <- A is b_from_gt * a_from_gt^-1 (A's before the weld, B's
  // from B's own keyframes): the weld's scale is its scale.
  const double known_scale = b_from_gt_.scale / a_from_gt_.scale;
  EXPECT_NEAR(m.scale, known_scale, 0.02 * known_scale);
  // One map: every keyframe of both in B's frame, consistent with one similarity to the truth.
  EXPECT_TRUE(a_->discarded());
  EXPECT_EQ(a_->NumKeyFrames(), 0);
  EXPECT_EQ(atlas_.LargestMap(), b_);
  std::vector<Eigen::Vector3d> gt, est;
  int from_a = 0;
  for (KeyFrame* kf : b_->KeyFrames()) {
    const bool in_a = frames_a_.count(kf) > 0;
    from_a += in_a;
    gt.push_back(CorridorPose(in_a ? frames_a_.at(kf) : frames_b_.at(kf)).Inverse().translation);
    est.push_back(kf->CameraCenter());
  }
  EXPECT_GE(from_a, 5);
  Sim3d merged_from_gt;
  const double residual = AlignCentres(gt, est, &merged_from_gt);
  const double path = 0.5 * 64 * merged_from_gt.scale;
  std::printf("merge: scale %.4f (known %.4f), %d + %zu keyframes, residual %.4f of the path\n",
              m.scale, known_scale, from_a, b_->KeyFrames().size() - from_a, residual / path);
  EXPECT_LT(residual, 0.01 * path);
  // A's keyframes, welded into B's frame, lie where the known similarity puts them.
  for (KeyFrame* kf : b_->KeyFrames()) {
    if (!frames_a_.count(kf)) continue;
    const Eigen::Vector3d expected =
        b_from_gt_ * CorridorPose(frames_a_.at(kf)).Inverse().translation;
    EXPECT_LT((kf->CameraCenter() - expected).norm(), 0.02 * path) << "keyframe " << kf->id();
  }
}

TEST_F(MergeOfTwoSyntheticMaps, TooFewInliersRejectsTheMergeAndLeavesBothMaps) {
  LoopCloserOptions strict;
  strict.min_sim3_inliers = 100000;
  Build(strict);
  EXPECT_TRUE(closer_->merges().empty());
  EXPECT_FALSE(a_->discarded());
  EXPECT_EQ(a_->NumKeyFrames(), kfs_a_);
  for (KeyFrame* kf : a_->KeyFrames()) EXPECT_EQ(kf->map(), a_);
  // A is untouched: still exact against the truth by its own similarity.
  Sim3d again;
  EXPECT_NEAR(AlignMap(*a_, frames_a_, &again), align_a_, 1e-12);
}

TEST_F(MergeOfTwoSyntheticMaps, LoopMergeOffKeepsTwoMaps) {
  LoopCloserOptions no_merge;
  no_merge.merge = false;
  Build(no_merge);
  EXPECT_TRUE(closer_->merges().empty());
  EXPECT_FALSE(a_->discarded());
  EXPECT_GT(b_->NumKeyFrames(), 0);
}

}  // namespace
}  // namespace abslam::loop
