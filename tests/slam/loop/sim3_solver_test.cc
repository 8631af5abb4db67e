// Sim(3) solver: RANSAC recovers a known similarity exactly, outliers are
// rejected, the refinement holds the answer, and too few inliers give no estimate.
#include "slam/loop/sim3_solver.h"

#include <gtest/gtest.h>

#include <random>

namespace abslam::loop {
namespace {

PinholeCamera Camera() { return PinholeCamera::FromHfov(640, 480, 90.0); }

// A known cam1_from_cam2 with scale 2.5 (the two keyframes' maps differ in scale).
Sim3d TrueSim3() {
  return Sim3d(
      2.5, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
      Eigen::Vector3d(0.8, -0.2, 1.5));
}

// Points in front of both cameras, with pixels from exact projection, and `outliers` of them
// moved in cam2 by metres.
std::vector<Sim3Match> Matches(const Sim3d& cam1_from_cam2, int n, int outliers, uint64_t seed) {
  const PinholeCamera cam = Camera();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Sim3Match> out;
  while (static_cast<int>(out.size()) < n) {
    Sim3Match m;
    m.p_in_cam2 = Eigen::Vector3d(3 * u(rng), 2 * u(rng), 6 + 3 * u(rng));
    m.p_in_cam1 = cam1_from_cam2 * m.p_in_cam2;
    if (m.p_in_cam1.z() < 1 || !cam.Project(m.p_in_cam1) || !cam.Project(m.p_in_cam2)) continue;
    m.uv1 = cam.ProjectUnchecked(m.p_in_cam1);
    m.uv2 = cam.ProjectUnchecked(m.p_in_cam2);
    out.push_back(m);
  }
  for (int i = 0; i < outliers; ++i) {
    out[i * 3].p_in_cam2 += Eigen::Vector3d(1.5 * u(rng), 1.5 * u(rng), 2.0);
  }
  return out;
}

void ExpectSim3Near(const Sim3d& a, const Sim3d& b, double tol) {
  EXPECT_NEAR(a.scale, b.scale, tol);
  EXPECT_LT(RotationAngle(a.rotation.conjugate() * b.rotation), tol);
  EXPECT_LT((a.translation - b.translation).norm(), tol);
}

TEST(Sim3Solver, RansacRecoversScaleWithOutliers) {
  const Sim3d truth = TrueSim3();
  const std::vector<Sim3Match> matches = Matches(truth, 120, 30, 2);
  const Sim3Estimate e = SolveSim3Ransac(Camera(), Camera(), matches, {});
  ASSERT_TRUE(e.ok);
  EXPECT_EQ(e.num_inliers, 90);
  for (int i = 0; i < 30; ++i) EXPECT_FALSE(e.inliers[i * 3]) << "outlier " << i * 3;
  ExpectSim3Near(e.cam1_from_cam2, truth, 1e-9);
}

TEST(Sim3Solver, RefinementCorrectsAPerturbedStart) {
  const Sim3d truth = TrueSim3();
  const std::vector<Sim3Match> matches = Matches(truth, 80, 10, 3);
  Sim3d start = truth;
  start.scale *= 1.03;
  start.translation += Eigen::Vector3d(0.02, -0.01, 0.03);
  start.rotation =
      start.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(0.004, Eigen::Vector3d::UnitY()));
  std::vector<bool> inliers(matches.size(), true);
  const int n = RefineSim3(Camera(), Camera(), matches, &start, &inliers);
  EXPECT_EQ(n, 70);
  ExpectSim3Near(start, truth, 1e-6);
}

TEST(Sim3Solver, TooFewInliersGiveNoEstimate) {
  // 12 consistent pairs among random ones: below the 15 needed.
  std::vector<Sim3Match> matches = Matches(TrueSim3(), 12, 0, 4);
  const std::vector<Sim3Match> other =
      Matches(Sim3d(0.5, Eigen::Quaterniond::Identity(), Eigen::Vector3d(3, 0, 0)), 10, 0, 5);
  matches.insert(matches.end(), other.begin(), other.end());
  const Sim3Estimate e = SolveSim3Ransac(Camera(), Camera(), matches, {});
  EXPECT_FALSE(e.ok);
  std::vector<bool> few(matches.size(), false);
  for (int i = 0; i < 8; ++i) few[i] = true;
  Sim3d s = TrueSim3();
  EXPECT_EQ(RefineSim3(Camera(), Camera(), matches, &s, &few), 0);
}

}  // namespace
}  // namespace abslam::loop
