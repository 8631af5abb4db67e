// Monocular two-view initialisation as in ORB-SLAM3's TwoViewReconstruction
// (docs/tracking.md): H and F by RANSAC over the same 8-point sets with a
// fixed seed, model selection by RH = SH / (SH + SF) > 0.5, decomposition and CheckRT.
// Inputs are undistorted pixels of matched keypoints; frame 1 is the reference.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam {

struct TwoViewOptions {
  double sigma_px = 1.0;
  int ransac_iterations = 200;
  uint64_t seed = 0;
  double min_parallax_deg = 1.0;
  int min_triangulated = 50;
  double homography_ratio = 0.5;  // RH above this selects H
  // Not in ORB-SLAM3: re-fit the selected model by least squares on its RANSAC inliers (twice,
  // kept only when the score rises) before decomposing: a smaller rotation error under pixel
  // noise and fewer refusals by the 0.9 * inliers rule (docs/tracking.md). false = ORB-SLAM3.
  bool refine_on_inliers = true;
  // Not in ORB-SLAM3: when the selected model's reconstruction is refused, try the other one.
  // On exactly planar synthetic scenes with noise RH is ~0.40-0.48 (F fits a plane as well as H
  // does), so the 0.5 rule picks F, which then fails; this lets H rescue it. false = ORB-SLAM3.
  bool fallback_to_other_model = false;
  void Check() const;
};

struct TwoViewResult {
  Rigid3d cam2_from_cam1;                  // |t| = 1 (arbitrary monocular scale)
  std::vector<Eigen::Vector3d> p_in_cam1;  // per input match; valid where triangulated[i]
  std::vector<bool> triangulated;          // per input match
  int num_triangulated = 0;
  double parallax_deg = 0.0;
  bool used_homography = false;
};

// Empty when the geometry is too weak (low parallax, ambiguous decomposition, too few points).
std::optional<TwoViewResult> ReconstructTwoView(const Eigen::Matrix3d& K,
                                                const std::vector<Eigen::Vector2d>& uv1,
                                                const std::vector<Eigen::Vector2d>& uv2,
                                                const TwoViewOptions& options = {});

}  // namespace abslam
