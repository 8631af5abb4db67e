// Bundle adjustment with Ceres: LM, Schur complement on the points, Huber on whitened errors,
// analytic Jacobians, one thread (docs/tracking.md, LocalBundleAdjustment).
#include "slam/optimize/bundle_adjuster.h"

#include <ceres/ceres.h>

#include <cmath>
#include <limits>
#include <memory>

#include "slam/optimize/reprojection_cost.h"
#include "slam/util/error.h"

namespace abslam {

void BaOptions::Check() const {
  Require(max_iterations >= 1, "BaOptions.max_iterations must be >= 1");
  Require(huber_delta > 0, "BaOptions.huber_delta must be > 0");
  Require(function_tolerance >= 0 && function_tolerance < 1,
          "BaOptions.function_tolerance must be in [0, 1)");
  Require(dense_schur_max_poses >= 0, "BaOptions.dense_schur_max_poses must be >= 0");
}

namespace {

// Stops the solve when the flag turns true. SOLVER_TERMINATE_SUCCESSFULLY keeps the last accepted
// LM step (every one lowers the cost), as g2o's force-stop flag does in ORB-SLAM3; SOLVER_ABORT
// would throw the partial work away.
class AbortCallback : public ceres::IterationCallback {
 public:
  explicit AbortCallback(const std::atomic<bool>* abort) : abort_(abort) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (abort_->load(std::memory_order_relaxed)) {
      aborted_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool aborted() const { return aborted_; }

 private:
  const std::atomic<bool>* abort_;
  bool aborted_ = false;
};

void CheckProblem(const BaProblem& problem) {
  const int num_poses = static_cast<int>(problem.poses.size());
  const int num_points = static_cast<int>(problem.points.size());
  for (const auto& obs : problem.observations) {
    Require(obs.pose >= 0 && obs.pose < num_poses,
            "BaProblem: observation pose index out of range");
    Require(obs.point >= 0 && obs.point < num_points,
            "BaProblem: observation point index out of range");
    Require(obs.inv_sigma2 > 0, "BaProblem: observation inv_sigma2 must be > 0");
  }
}

void FillPerObservation(const PinholeCamera& camera, const BaProblem& problem, BaSummary* summary) {
  const size_t m = problem.observations.size();
  summary->chi2.resize(m);
  summary->positive_depth.resize(m);
  for (size_t k = 0; k < m; ++k) {
    const auto& obs = problem.observations[k];
    const Eigen::Vector3d p_cam =
        problem.poses[obs.pose].cam_from_world * problem.points[obs.point].p_in_world;
    summary->positive_depth[k] = p_cam.z() > 0;
    if (p_cam.z() == 0.0) {
      summary->chi2[k] = std::numeric_limits<double>::infinity();
      continue;
    }
    const Eigen::Vector2d e = camera.ProjectUnchecked(p_cam) - obs.uv;
    summary->chi2[k] = e.squaredNorm() * obs.inv_sigma2;
  }
}

}  // namespace

BaSummary SolveBundleAdjustment(const PinholeCamera& camera, BaProblem* problem,
                                const BaOptions& options) {
  options.Check();
  Require(problem != nullptr, "SolveBundleAdjustment: problem is null");
  CheckProblem(*problem);
  BaSummary summary;
  const int num_poses = static_cast<int>(problem->poses.size());
  const int num_points = static_cast<int>(problem->points.size());

  std::vector<double> pose_blocks(static_cast<size_t>(num_poses) * kPoseAmbientSize);
  for (int i = 0; i < num_poses; ++i)
    PoseToBlock(problem->poses[i].cam_from_world, &pose_blocks[i * kPoseAmbientSize]);
  std::vector<double> point_blocks(static_cast<size_t>(num_points) * 3);
  for (int j = 0; j < num_points; ++j) {
    Eigen::Map<Eigen::Vector3d> block(&point_blocks[j * 3]);
    block = problem->points[j].p_in_world;
  }

  ceres::HuberLoss huber(options.huber_delta);
  PoseManifold manifold;
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  std::vector<bool> pose_used(num_poses, false), point_used(num_points, false);
  for (const auto& obs : problem->observations) {
    auto* cost = new BaReprojectionCost(camera.fx, camera.fy, camera.cx, camera.cy, obs.uv,
                                        std::sqrt(obs.inv_sigma2));
    ceres_problem.AddResidualBlock(cost, options.robust ? &huber : nullptr,
                                   &pose_blocks[obs.pose * kPoseAmbientSize],
                                   &point_blocks[obs.point * 3]);
    pose_used[obs.pose] = true;
    point_used[obs.point] = true;
  }

  // Points eliminated first (Schur), then poses. Fixed blocks are held constant.
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  int num_variable_poses = 0;
  for (int i = 0; i < num_poses; ++i) {
    if (!pose_used[i]) continue;
    double* block = &pose_blocks[i * kPoseAmbientSize];
    ceres_problem.SetManifold(block, &manifold);
    if (problem->poses[i].fixed) {
      ceres_problem.SetParameterBlockConstant(block);
    } else {
      ++num_variable_poses;
    }
    ordering->AddElementToGroup(block, 1);
  }
  for (int j = 0; j < num_points; ++j) {
    if (!point_used[j]) continue;
    double* block = &point_blocks[j * 3];
    if (problem->points[j].fixed) ceres_problem.SetParameterBlockConstant(block);
    ordering->AddElementToGroup(block, 0);
  }

  const bool already_aborted =
      options.abort != nullptr && options.abort->load(std::memory_order_relaxed);
  if (problem->observations.empty() || already_aborted) {
    summary.aborted = already_aborted;
    FillPerObservation(camera, *problem, &summary);
    return summary;
  }

  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = num_variable_poses <= options.dense_schur_max_poses ? ceres::DENSE_SCHUR
                                                                             : ceres::SPARSE_SCHUR;
  o.linear_solver_ordering = ordering;
  o.max_num_iterations = options.max_iterations;
  // LM stops once an iteration lowers the cost by less than this fraction.
  o.function_tolerance = options.function_tolerance;
  o.num_threads = 1;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  std::unique_ptr<AbortCallback> callback;
  if (options.abort != nullptr) {
    callback = std::make_unique<AbortCallback>(options.abort);
    o.callbacks.push_back(callback.get());
  }
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(o, &ceres_problem, &ceres_summary);

  summary.iterations = ceres_summary.num_successful_steps + ceres_summary.num_unsuccessful_steps;
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.aborted = callback != nullptr && callback->aborted();

  for (int i = 0; i < num_poses; ++i) {
    if (pose_used[i] && !problem->poses[i].fixed) {
      problem->poses[i].cam_from_world = PoseFromBlock(&pose_blocks[i * kPoseAmbientSize]);
    }
  }
  for (int j = 0; j < num_points; ++j) {
    if (point_used[j] && !problem->points[j].fixed) {
      problem->points[j].p_in_world = Eigen::Map<const Eigen::Vector3d>(&point_blocks[j * 3]);
    }
  }
  FillPerObservation(camera, *problem, &summary);
  return summary;
}

}  // namespace abslam
