// ORB-SLAM3's PoseOptimization with Ceres (docs/tracking.md).
#include "slam/optimize/pose_optimizer.h"

#include <ceres/ceres.h>

#include <cmath>
#include <memory>

#include "slam/optimize/reprojection_cost.h"
#include "slam/util/error.h"

namespace abslam {

void PoseOptimizerOptions::Check() const {
  Require(rounds >= 1, "PoseOptimizerOptions.rounds must be >= 1");
  Require(iterations_per_round >= 1, "PoseOptimizerOptions.iterations_per_round must be >= 1");
  Require(chi2_threshold > 0, "PoseOptimizerOptions.chi2_threshold must be > 0");
  Require(huber_delta > 0, "PoseOptimizerOptions.huber_delta must be > 0");
}

namespace {

constexpr int kMinInliersToContinue = 10;

ceres::Solver::Options MakeSolverOptions(int iterations) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // 2N x 6 Jacobian: the normal equations are 6x6 and well conditioned for a pose.
  o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  o.max_num_iterations = iterations;
  o.num_threads = 1;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  return o;
}

}  // namespace

PoseOptimizerResult OptimizePose(const PinholeCamera& camera, const Rigid3d& initial_cam_from_world,
                                 const std::vector<PoseObservation>& observations,
                                 const PoseOptimizerOptions& options) {
  options.Check();
  PoseOptimizerResult result;
  result.cam_from_world = initial_cam_from_world;
  const int n = static_cast<int>(observations.size());
  result.is_outlier.assign(n, false);
  if (n < 3) return result;

  std::vector<std::unique_ptr<PoseOnlyReprojectionCost>> costs;
  costs.reserve(n);
  for (const auto& obs : observations) {
    Require(obs.inv_sigma2 > 0, "OptimizePose: inv_sigma2 must be > 0");
    costs.push_back(std::make_unique<PoseOnlyReprojectionCost>(camera.fx, camera.fy, camera.cx,
                                                               camera.cy, obs.p_in_world, obs.uv,
                                                               std::sqrt(obs.inv_sigma2)));
  }
  ceres::HuberLoss huber(options.huber_delta);
  PoseManifold manifold;
  const ceres::Solver::Options solver_options = MakeSolverOptions(options.iterations_per_round);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;

  double pose[kPoseAmbientSize];
  int num_bad = 0;
  for (int round = 0; round < options.rounds; ++round) {
    // As ORB-SLAM3: every round restarts from the initial pose with the current inlier set.
    PoseToBlock(initial_cam_from_world, pose);
    const bool robust = round < options.rounds - 1;
    ceres::Problem problem(problem_options);
    int num_edges = 0;
    for (int i = 0; i < n; ++i) {
      if (result.is_outlier[i]) continue;
      problem.AddResidualBlock(costs[i].get(), robust ? &huber : nullptr, pose);
      ++num_edges;
    }
    if (num_edges > 0) {
      problem.SetManifold(pose, &manifold);
      ceres::Solver::Summary summary;
      ceres::Solve(solver_options, &problem, &summary);
    }
    // Reclassify every observation at the new pose; outliers can come back. A point behind the
    // camera is an outlier too (g2o's mono edge does not test depth; projection there is
    // meaningless).
    num_bad = 0;
    const double* params[] = {pose};
    for (int i = 0; i < n; ++i) {
      double r[2];
      costs[i]->Evaluate(params, r, nullptr);
      const double chi2 = r[0] * r[0] + r[1] * r[1];
      const Eigen::Vector3d p_cam = PoseFromBlock(pose) * observations[i].p_in_world;
      const bool bad = !(chi2 <= options.chi2_threshold) || !(p_cam.z() > 0);
      result.is_outlier[i] = bad;
      num_bad += bad ? 1 : 0;
    }
    if (n - num_bad < kMinInliersToContinue) break;
  }
  result.cam_from_world = PoseFromBlock(pose);
  result.num_inliers = n - num_bad;
  result.ok = true;
  return result;
}

}  // namespace abslam
