// Segment drift (slam/eval/drift.h): a scale change and a rotation error put into an estimate
// show up in the segments where they were put, and the segment cut follows the stated rule.
#include "slam/eval/drift.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/util/error.h"
#include "tests/slam/eval/test_util.h"

namespace abslam::eval {
namespace {

// A drive along a gentle arc, about 1 m per pose, 30 Hz.
Trajectory Arc(size_t n) {
  Trajectory t;
  t.name = "gt";
  for (size_t i = 0; i < n; ++i) {
    const double a = 0.01 * i;
    t.Add(10.0 + i / 30.0,
          Rigid3d(Eigen::Quaterniond::Identity(),
                  Eigen::Vector3d(100.0 * std::sin(a), 0.0, 100.0 * (1 - std::cos(a)))));
  }
  return t;
}

TEST(SegmentDrift, ScaleDropInTheSecondHalfShowsInItsSegment) {
  const Trajectory gt = Arc(101);
  // The estimate takes the ground truth's steps at full length for the first 50 and at 0.8
  // after, then is moved by a similarity: its local scale drops by 0.8 in the second half
  // whatever the alignment.
  Trajectory est;
  est.name = "est";
  Eigen::Vector3d p = gt.world_from_cam[0].translation;
  for (size_t i = 0; i < gt.size(); ++i) {
    if (i > 0) {
      const Eigen::Vector3d step =
          gt.world_from_cam[i].translation - gt.world_from_cam[i - 1].translation;
      p += (i <= 50 ? 1.0 : 0.8) * step;
    }
    est.Add(gt.timestamps_s[i], Rigid3d(gt.world_from_cam[i].rotation, p));
  }
  std::mt19937 rng(7);
  const Trajectory moved = testing::Transformed(est, testing::RandomSim3(rng), "est");
  const EvalResult r = EvaluateTrajectories(gt, moved);
  const std::vector<SegmentDrift> s = SegmentDrifts(gt, moved, r, 51);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].last_pair, 50u);
  EXPECT_NEAR(s[1].local_scale / s[0].local_scale, 0.8, 1e-6);
  EXPECT_NEAR(s[0].gt_length_m, 50 * 2 * 100.0 * std::sin(0.005), 1e-6);
  EXPECT_LT(s[0].rotation_drift_deg, 1e-6);
  EXPECT_LT(s[1].rotation_drift_deg, 1e-6);
  // The fit spreads the error over both halves.
  EXPECT_GT(s[0].ate_rmse_m, 0.1);
  EXPECT_GT(s[1].ate_rmse_m, 0.1);
}

TEST(SegmentDrift, YawErrorGrowsOnlyWhereItIsPut) {
  const Trajectory gt = Arc(40);
  Trajectory est;
  est.name = "est";
  double yaw_deg = 0.0;
  for (size_t i = 0; i < gt.size(); ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()));
    est.Add(gt.timestamps_s[i], Rigid3d(q, gt.world_from_cam[i].translation));
    if (i >= 20) yaw_deg += 0.1;  // from pose 20 on, 0.1 deg more per pose
  }
  const EvalResult r = EvaluateTrajectories(gt, est);
  const std::vector<SegmentDrift> s = SegmentDrifts(gt, est, r, 20);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_LT(s[0].rotation_drift_deg, 1e-6);
  EXPECT_NEAR(s[1].rotation_drift_deg, 1.9, 1e-6);  // poses 20 -> 39: 19 steps
  EXPECT_NEAR(s[0].local_scale, 1.0, 1e-6);
  EXPECT_NEAR(s[1].local_scale, 1.0, 1e-6);
}

TEST(SegmentDrift, ARemainderOfOnePairJoinsTheLastSegment) {
  const Trajectory gt = Arc(102);
  const EvalResult r101 = EvaluateTrajectories(Arc(101), Arc(101));
  const std::vector<SegmentDrift> a = SegmentDrifts(Arc(101), Arc(101), r101, 50);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].first_pair, 50u);
  EXPECT_EQ(a[1].last_pair, 100u);
  const EvalResult r102 = EvaluateTrajectories(gt, gt);
  const std::vector<SegmentDrift> b = SegmentDrifts(gt, gt, r102, 50);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[2].first_pair, 100u);
  EXPECT_EQ(b[2].last_pair, 101u);
  EXPECT_NEAR(b[2].local_scale, 1.0, 1e-9);
}

TEST(SegmentDrift, LengthBelowTwoIsRefused) {
  const Trajectory gt = Arc(10);
  const EvalResult r = EvaluateTrajectories(gt, gt);
  EXPECT_THROW(SegmentDrifts(gt, gt, r, 1), InputError);
}

}  // namespace
}  // namespace abslam::eval
