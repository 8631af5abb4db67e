// Motion-only bundle adjustment (ORB-SLAM3's PoseOptimization, docs/tracking.md),
// with Ceres: residual = (project(cam_from_world * X) - uv) * sqrt(inv_sigma2), Huber sqrt(5.991),
// 4 rounds of 10 iterations with chi2 5.991 reclassification, robust kernel off in the last round.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam {

struct PoseObservation {
  Eigen::Vector3d p_in_world;
  Eigen::Vector2d uv;       // undistorted pixel
  double inv_sigma2 = 1.0;  // 1 / scale(octave)^2
};

struct PoseOptimizerOptions {
  int rounds = 4;
  int iterations_per_round = 10;
  double chi2_threshold = 5.991;
  double huber_delta = 2.447651936;  // sqrt(5.991)
  void Check() const;
};

struct PoseOptimizerResult {
  Rigid3d cam_from_world;
  std::vector<bool> is_outlier;  // per observation, after the last round
  int num_inliers = 0;
  bool ok = false;  // false when fewer than 3 observations were given
};

PoseOptimizerResult OptimizePose(const PinholeCamera& camera, const Rigid3d& initial_cam_from_world,
                                 const std::vector<PoseObservation>& observations,
                                 const PoseOptimizerOptions& options = {});

}  // namespace abslam
