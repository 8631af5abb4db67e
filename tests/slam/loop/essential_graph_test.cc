// Essential graph: a ring of keyframes whose odometry drifts in rotation, translation and
// scale closes when a loop edge is added, and the loop error drops to near zero.
#include "slam/loop/essential_graph.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "slam/util/error.h"

namespace abslam::loop {
namespace {

constexpr int kRing = 60;

// Ground truth: cameras on a circle of radius 50 m, looking along the tangent.
Sim3d TruePose(int k) {
  const double a = 2 * M_PI * k / kRing;
  const Eigen::Quaterniond world_from_cam(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d centre(50 * std::cos(a), 50 * std::sin(a), 0);
  return Sim3d(1.0, world_from_cam, centre).Inverse();
}

// Odometry with drift: every step is measured with a small rotation, a translation bias and
// a scale of 1.01 (monocular scale drift); the estimate chains those steps from vertex 0.
EssentialGraph DriftingRing(bool with_loop) {
  EssentialGraph g;
  g.vertices.resize(kRing);
  g.vertices[0] = {TruePose(0), true};
  const Sim3d drift(
      1.01, Eigen::Quaterniond(Eigen::AngleAxisd(0.004, Eigen::Vector3d(0.3, 0.2, 1).normalized())),
      Eigen::Vector3d(0.02, 0.01, 0.03));
  for (int k = 1; k < kRing; ++k) {
    const Sim3d true_step = TruePose(k) * TruePose(k - 1).Inverse();  // k_from_(k-1)
    const Sim3d measured = drift * true_step;
    g.vertices[k].cam_from_world = measured * g.vertices[k - 1].cam_from_world;
    g.edges.push_back({k, k - 1, measured, 1.0});
  }
  if (with_loop) {
    // Loop: the last keyframe sees the first; the loop measurement is the truth.
    g.edges.push_back({kRing - 1, 0, TruePose(kRing - 1) * TruePose(0).Inverse(), 1.0});
  }
  return g;
}

double LoopError(const EssentialGraph& g) {
  EssentialGraph::Edge loop{kRing - 1, 0, TruePose(kRing - 1) * TruePose(0).Inverse(), 1.0};
  return EdgeError(g, loop).norm();
}

double PositionError(const EssentialGraph& g) {
  double worst = 0;
  for (int k = 0; k < kRing; ++k) {
    const Eigen::Vector3d est = g.vertices[k].cam_from_world.Inverse().translation;
    const Eigen::Vector3d truth = TruePose(k).Inverse().translation;
    worst = std::max(worst, (est - truth).norm());
  }
  return worst;
}

TEST(EssentialGraph, ClosesADriftingRing) {
  EssentialGraph g = DriftingRing(true);
  const double before = LoopError(g), position_before = PositionError(g);
  EXPECT_GT(before, 0.5);
  EXPECT_GT(position_before, 20.0);
  const EssentialGraphSummary s = OptimizeEssentialGraph(&g);
  EXPECT_FALSE(s.aborted);
  EXPECT_LT(s.final_cost, 1e-2 * s.initial_cost);
  // The drift spreads over the ring: every edge keeps a small residual, the loop one too.
  EXPECT_LT(LoopError(g), 0.02 * before);
  EXPECT_LT(PositionError(g), 0.1 * position_before);
}

TEST(EssentialGraph, WithoutALoopNothingMoves) {
  EssentialGraph g = DriftingRing(false);
  const EssentialGraph start = g;
  OptimizeEssentialGraph(&g);
  for (int k = 0; k < kRing; ++k) {
    EXPECT_LT(
        (g.vertices[k].cam_from_world.translation - start.vertices[k].cam_from_world.translation)
            .norm(),
        1e-6);
  }
}

TEST(EssentialGraph, AbortLeavesVerticesUntouched) {
  EssentialGraph g = DriftingRing(true);
  const EssentialGraph start = g;
  std::atomic<bool> abort{true};
  EssentialGraphOptions o;
  o.abort = &abort;
  const EssentialGraphSummary s = OptimizeEssentialGraph(&g, o);
  EXPECT_TRUE(s.aborted);
  for (int k = 0; k < kRing; ++k) {
    EXPECT_EQ(g.vertices[k].cam_from_world.translation,
              start.vertices[k].cam_from_world.translation);
  }
}

TEST(EssentialGraph, RejectsAGraphWithoutGauge) {
  EssentialGraph g = DriftingRing(true);
  g.vertices[0].fixed = false;
  EXPECT_THROW(OptimizeEssentialGraph(&g), InputError);
}

}  // namespace
}  // namespace abslam::loop
