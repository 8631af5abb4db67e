// Monocular Sim(3) between two keyframes with free scale, from map points seen by both: the
// closed-form alignment of slam/geometry/point_alignment.h (Horn's scale) on 3-point samples
// inside RANSAC, an inlier test by reprojection in both images, then a Ceres refinement of the 7
// parameters with the points held fixed (loop closing and map merging, docs/loop-closing.md). The
// solver knows nothing of the map classes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam::loop {

// One correspondence: the same world point in each keyframe's camera frame, and where each
// keyframe observed it (undistorted pixels) with the variance of its pyramid level.
struct Sim3Match {
  Eigen::Vector3d p_in_cam1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_in_cam2 = Eigen::Vector3d::Zero();
  Eigen::Vector2d uv1 = Eigen::Vector2d::Zero();
  Eigen::Vector2d uv2 = Eigen::Vector2d::Zero();
  double sigma2_1 = 1.0, sigma2_2 = 1.0;
};

struct Sim3RansacOptions {
  double probability = 0.99;
  int min_inliers = 15;
  int max_iterations = 300;
  double chi2 = 9.210;  // squared reprojection error / sigma2 per image (2 dof, 99 %)
  uint64_t seed = 1;
  void Check() const;
};

struct Sim3Estimate {
  bool ok = false;
  Sim3d cam1_from_cam2;
  std::vector<bool> inliers;
  int num_inliers = 0;
  int iterations = 0;
};

// Inlier test of one similarity: the point of cam2 mapped into cam1 reprojects within chi2 of
// uv1, and the point of cam1 mapped back reprojects within chi2 of uv2.
std::vector<bool> Sim3Inliers(const PinholeCamera& cam1, const PinholeCamera& cam2,
                              const std::vector<Sim3Match>& matches, const Sim3d& cam1_from_cam2,
                              double chi2, int* count);

Sim3Estimate SolveSim3Ransac(const PinholeCamera& cam1, const PinholeCamera& cam2,
                             const std::vector<Sim3Match>& matches,
                             const Sim3RansacOptions& options);

struct Sim3RefineOptions {
  double huber_delta = 3.1622776601683795;  // sqrt(10)
  double chi2 = 10.0;                       // a pair is dropped above this in either image
  int first_iterations = 5, second_iterations = 10;
  void Check() const;
};

// Refines cam1_from_cam2 over the pairs marked in *inliers (two reprojection residuals per
// pair, Huber), drops the pairs above chi2, then solves again without the robust kernel.
// Updates *inliers; returns the number of inliers left (the estimate is unchanged below 10).
int RefineSim3(const PinholeCamera& cam1, const PinholeCamera& cam2,
               const std::vector<Sim3Match>& matches, Sim3d* cam1_from_cam2,
               std::vector<bool>* inliers, const Sim3RefineOptions& options = {});

}  // namespace abslam::loop
