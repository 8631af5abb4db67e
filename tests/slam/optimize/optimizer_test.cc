// Pose-only optimisation and bundle adjustment against exact synthetic truth.
#include <gtest/gtest.h>

#include <atomic>

#include "slam/optimize/bundle_adjuster.h"
#include "slam/optimize/pose_optimizer.h"
#include "tests/slam/optimize/optimize_test_util.h"

namespace abslam {
namespace {

using testing_util::MakeBaScene;
using testing_util::Perturb;
using testing_util::TestCamera;

// Observations of one camera of the synthetic scene; `outliers` of them get a wrong pixel.
std::vector<PoseObservation> PoseScene(const Rigid3d& cam_from_world, int n, double noise_px,
                                       int outliers, uint64_t seed, std::vector<bool>* is_outlier) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const PinholeCamera cam = TestCamera();
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  std::vector<PoseObservation> obs;
  is_outlier->assign(n, false);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d uv(u01(rng) * 639, u01(rng) * 479);
    const Eigen::Vector3d pc = cam.Unproject(uv) * (3.0 + 10.0 * u01(rng));
    PoseObservation o;
    o.p_in_world = world_from_cam * pc;
    const int octave = static_cast<int>(rng() % 4);
    const double scale = std::pow(1.2, octave);
    o.inv_sigma2 = 1.0 / (scale * scale);
    o.uv = uv + noise_px * scale * Eigen::Vector2d(gauss(rng), gauss(rng));
    obs.push_back(o);
  }
  for (int k = 0; k < outliers; ++k) {
    const int i = static_cast<int>(rng() % static_cast<uint64_t>(n));
    const Eigen::Vector2d shift(20 + 40 * u01(rng), -(15 + 30 * u01(rng)));
    obs[i].uv += shift;
    (*is_outlier)[i] = true;
  }
  return obs;
}

Rigid3d TruePose() {
  return Rigid3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.1, 1.0, -0.2).normalized())),
      Eigen::Vector3d(0.5, -0.2, 1.0));
}

Rigid3d PerturbPose(const Rigid3d& T, double rot_rad, const Eigen::Vector3d& dt) {
  const Eigen::Quaterniond dq(
      Eigen::AngleAxisd(rot_rad, Eigen::Vector3d(1, 0.5, -0.3).normalized()));
  return Rigid3d(dq * T.rotation, T.translation + dt);
}

double RotErr(const Rigid3d& a, const Rigid3d& b) {
  return RotationAngle(a.rotation * b.rotation.conjugate());
}

TEST(OptimizePose, RecoversPerturbedPoseExactly) {
  std::vector<bool> is_outlier;
  const auto obs = PoseScene(TruePose(), 300, 0.0, 0, 1, &is_outlier);
  const Rigid3d start = PerturbPose(TruePose(), 0.03, Eigen::Vector3d(0.1, -0.05, 0.08));
  const PoseOptimizerResult r = OptimizePose(TestCamera(), start, obs);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.num_inliers, 300);
  EXPECT_LT(RotErr(r.cam_from_world, TruePose()), 1e-9);
  EXPECT_LT((r.cam_from_world.translation - TruePose().translation).norm(), 1e-8);
}

TEST(OptimizePose, FlagsInjectedOutliersWithNoise) {
  std::vector<bool> is_outlier;
  const auto obs = PoseScene(TruePose(), 300, 0.5, 60, 2, &is_outlier);
  const Rigid3d start = PerturbPose(TruePose(), 0.01, Eigen::Vector3d(0.05, 0.02, -0.04));
  const PoseOptimizerResult r = OptimizePose(TestCamera(), start, obs);
  ASSERT_TRUE(r.ok);
  int missed = 0, false_alarms = 0, true_outliers = 0;
  for (size_t i = 0; i < obs.size(); ++i) {
    true_outliers += is_outlier[i];
    missed += is_outlier[i] && !r.is_outlier[i];
    false_alarms += !is_outlier[i] && r.is_outlier[i];
  }
  EXPECT_EQ(missed, 0);
  // chi2 > 5.991 happens to ~5% of true inliers at sigma = noise.
  EXPECT_LT(false_alarms, 15);
  EXPECT_EQ(r.num_inliers, static_cast<int>(obs.size()) - true_outliers + missed - false_alarms);
  EXPECT_LT(RotErr(r.cam_from_world, TruePose()), 0.05 * M_PI / 180);
  EXPECT_LT((r.cam_from_world.translation - TruePose().translation).norm(), 0.01);
}

TEST(OptimizePose, OutliersCanReturn) {
  // A start far enough that many true inliers exceed chi2 5.991 after the first robust round,
  // yet all must be back in the inlier set at the end.
  std::vector<bool> is_outlier;
  const auto obs = PoseScene(TruePose(), 200, 0.0, 0, 3, &is_outlier);
  PoseOptimizerOptions one_round;
  one_round.rounds = 1;
  one_round.iterations_per_round = 1;
  const Rigid3d start = PerturbPose(TruePose(), 0.08, Eigen::Vector3d(0.3, 0.2, -0.2));
  const PoseOptimizerResult early = OptimizePose(TestCamera(), start, obs, one_round);
  const PoseOptimizerResult r = OptimizePose(TestCamera(), start, obs);
  EXPECT_LT(early.num_inliers, 200);
  EXPECT_EQ(r.num_inliers, 200);
  EXPECT_LT(RotErr(r.cam_from_world, TruePose()), 1e-8);
}

TEST(OptimizePose, PointBehindCameraIsAnOutlier) {
  std::vector<bool> is_outlier;
  auto obs = PoseScene(TruePose(), 50, 0.0, 0, 6, &is_outlier);
  const Rigid3d world_from_cam = TruePose().Inverse();
  // On the optical axis, behind the camera, observed at the principal point.
  obs[7].p_in_world = world_from_cam * Eigen::Vector3d(0, 0, -4.0);
  obs[7].uv = Eigen::Vector2d(TestCamera().cx, TestCamera().cy);
  const PoseOptimizerResult r = OptimizePose(TestCamera(), TruePose(), obs);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.is_outlier[7]);
  EXPECT_EQ(r.num_inliers, 49);
  EXPECT_LT(RotErr(r.cam_from_world, TruePose()), 1e-9);
}

TEST(OptimizePose, TooFewObservations) {
  std::vector<bool> is_outlier;
  const auto obs = PoseScene(TruePose(), 2, 0.0, 0, 4, &is_outlier);
  const PoseOptimizerResult r = OptimizePose(TestCamera(), TruePose(), obs);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.num_inliers, 0);
  EXPECT_THROW(OptimizePose(TestCamera(), TruePose(), obs, PoseOptimizerOptions{0, 10, 5.991, 2.4}),
               std::exception);
}

TEST(OptimizePose, Deterministic) {
  std::vector<bool> is_outlier;
  const auto obs = PoseScene(TruePose(), 300, 1.0, 40, 5, &is_outlier);
  const Rigid3d start = PerturbPose(TruePose(), 0.02, Eigen::Vector3d(0.05, 0.02, -0.04));
  const auto a = OptimizePose(TestCamera(), start, obs);
  const auto b = OptimizePose(TestCamera(), start, obs);
  EXPECT_EQ(a.cam_from_world.rotation.coeffs(), b.cam_from_world.rotation.coeffs());
  EXPECT_EQ(a.cam_from_world.translation, b.cam_from_world.translation);
  EXPECT_EQ(a.is_outlier, b.is_outlier);
}

struct BaErrors {
  double max_rot = 0, max_trans = 0, median_point = 0;
};

BaErrors Errors(const BaProblem& p, const std::vector<Rigid3d>& poses,
                const std::vector<Eigen::Vector3d>& points) {
  BaErrors e;
  for (size_t i = 0; i < poses.size(); ++i) {
    e.max_rot = std::max(e.max_rot, RotErr(p.poses[i].cam_from_world, poses[i]));
    e.max_trans = std::max(
        e.max_trans,
        (p.poses[i].cam_from_world.Inverse().translation - poses[i].Inverse().translation).norm());
  }
  std::vector<double> d;
  for (size_t j = 0; j < points.size(); ++j)
    d.push_back((p.points[j].p_in_world - points[j]).norm());
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  e.median_point = d[d.size() / 2];
  return e;
}

TEST(BundleAdjustment, ExactSceneConvergesToTruth) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  BaProblem p = MakeBaScene(6, 400, 0.0, 1, &poses, &points);
  p.poses[0].fixed = p.poses[1].fixed = true;  // gauge and scale
  Perturb(&p, 0.01, 0.05, 0.1, 2);
  BaOptions o;
  o.max_iterations = 50;
  const BaSummary s = SolveBundleAdjustment(TestCamera(), &p, o);
  const BaErrors e = Errors(p, poses, points);
  EXPECT_LT(e.max_rot, 1e-7);
  EXPECT_LT(e.max_trans, 1e-6);
  EXPECT_LT(e.median_point, 1e-6);
  EXPECT_LT(s.final_cost, 1e-12 * s.initial_cost + 1e-12);
  ASSERT_EQ(s.chi2.size(), p.observations.size());
  for (size_t k = 0; k < s.chi2.size(); ++k) {
    EXPECT_LT(s.chi2[k], 1e-8);
    EXPECT_TRUE(s.positive_depth[k]);
  }
}

TEST(BundleAdjustment, NoisySceneConvergesNearTruth) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  BaProblem p = MakeBaScene(8, 600, 0.5, 3, &poses, &points);
  p.poses[0].fixed = p.poses[1].fixed = true;
  const BaErrors truth_start = Errors(p, poses, points);
  EXPECT_EQ(truth_start.max_rot, 0.0);
  Perturb(&p, 0.01, 0.05, 0.2, 4);
  const BaErrors before = Errors(p, poses, points);
  BaOptions o;
  o.max_iterations = 20;
  const BaSummary s = SolveBundleAdjustment(TestCamera(), &p, o);
  const BaErrors e = Errors(p, poses, points);
  EXPECT_LT(s.final_cost, s.initial_cost);
  EXPECT_LT(e.max_rot, 0.05 * M_PI / 180);
  EXPECT_LT(e.max_trans, 0.01);
  EXPECT_LT(e.median_point, 0.05);
  EXPECT_LT(e.median_point, 0.3 * before.median_point);
  // Fixed poses do not move.
  EXPECT_EQ(p.poses[0].cam_from_world.translation, poses[0].translation);
  // Whitened residuals at sigma = noise: ~5% exceed 5.991.
  int over = 0;
  for (double c : s.chi2) over += c > 5.991;
  EXPECT_LT(over, static_cast<int>(0.08 * s.chi2.size()));
}

TEST(BundleAdjustment, FlagsNegativeDepthAndOutlierChi2) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  BaProblem p = MakeBaScene(4, 100, 0.0, 5, &poses, &points);
  for (auto& pose : p.poses) pose.fixed = true;
  p.points[0].fixed = true;
  p.points[0].p_in_world = -p.points[0].p_in_world;  // behind every camera
  const size_t last = p.observations.size() - 1;
  ASSERT_NE(p.observations[last].point, 0);
  p.observations[last].uv += Eigen::Vector2d(30, 0);  // an outlier pixel
  for (auto& pt : p.points) pt.fixed = true;
  const BaSummary s = SolveBundleAdjustment(TestCamera(), &p);
  for (size_t k = 0; k < p.observations.size(); ++k) {
    if (p.observations[k].point == 0) {
      EXPECT_FALSE(s.positive_depth[k]);
    } else {
      EXPECT_TRUE(s.positive_depth[k]);
    }
  }
  EXPECT_NEAR(s.chi2[last], 900.0 * p.observations[last].inv_sigma2, 1e-6);
}

TEST(BundleAdjustment, AbortFlagStopsTheSolve) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  BaProblem p = MakeBaScene(5, 200, 0.5, 6, &poses, &points);
  p.poses[0].fixed = p.poses[1].fixed = true;
  Perturb(&p, 0.01, 0.05, 0.2, 7);
  const BaProblem before = p;
  std::atomic<bool> abort{true};
  BaOptions o;
  o.abort = &abort;
  const BaSummary s = SolveBundleAdjustment(TestCamera(), &p, o);
  EXPECT_TRUE(s.aborted);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(p.points[3].p_in_world, before.points[3].p_in_world);
  EXPECT_EQ(s.chi2.size(), p.observations.size());
  abort = false;
  const BaSummary s2 = SolveBundleAdjustment(TestCamera(), &p, o);
  EXPECT_FALSE(s2.aborted);
  EXPECT_GT(s2.iterations, 0);
}

TEST(BundleAdjustment, Deterministic) {
  std::vector<Rigid3d> poses;
  std::vector<Eigen::Vector3d> points;
  BaProblem a = MakeBaScene(6, 300, 1.0, 8, &poses, &points);
  a.poses[0].fixed = a.poses[1].fixed = true;
  Perturb(&a, 0.01, 0.05, 0.2, 9);
  BaProblem b = a;
  const BaSummary sa = SolveBundleAdjustment(TestCamera(), &a);
  const BaSummary sb = SolveBundleAdjustment(TestCamera(), &b);
  EXPECT_EQ(sa.final_cost, sb.final_cost);
  EXPECT_EQ(sa.chi2, sb.chi2);
  for (size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_EQ(a.poses[i].cam_from_world.rotation.coeffs(),
              b.poses[i].cam_from_world.rotation.coeffs());
    EXPECT_EQ(a.poses[i].cam_from_world.translation, b.poses[i].cam_from_world.translation);
  }
  for (size_t j = 0; j < a.points.size(); ++j)
    EXPECT_EQ(a.points[j].p_in_world, b.points[j].p_in_world);
}

TEST(BundleAdjustment, RejectsBadIndices) {
  BaProblem p;
  p.poses.push_back({Rigid3d(), false});
  p.points.push_back({Eigen::Vector3d(0, 0, 5), false});
  p.observations.push_back({0, 3, Eigen::Vector2d(1, 1), 1.0});
  EXPECT_THROW(SolveBundleAdjustment(TestCamera(), &p), std::exception);
}

}  // namespace
}  // namespace abslam
