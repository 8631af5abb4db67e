// Absolute pose from 2D-3D correspondences with RANSAC (relocalisation, flow outlier rejection),
// and linear triangulation. Pixels are undistorted.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam {

struct PnpRansacOptions {
  double reprojection_threshold_px = 2.5;  // ~ sqrt(5.991) at sigma 1
  int max_iterations = 300;
  double confidence = 0.99;
  int min_inliers = 10;
  uint64_t seed = 0;  // deterministic sampling
  void Check() const;
};

struct PnpResult {
  Rigid3d cam_from_world;
  std::vector<int> inliers;  // indices into the inputs
};

std::optional<PnpResult> SolvePnpRansac(const Eigen::Matrix3d& K,
                                        const std::vector<Eigen::Vector3d>& p_in_world,
                                        const std::vector<Eigen::Vector2d>& uv,
                                        const PnpRansacOptions& options = {});

}  // namespace abslam
