// Closed-form similarity between two sets of corresponding 3-D points (Umeyama 1991): the
// trajectory alignment of the evaluation and the minimal and refitted solutions of the loop
// stage's Sim(3) RANSAC share it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam {

// How the scale of the similarity is estimated.
enum class AlignScale {
  kFixed,    // scale 1 (SE(3) alignment)
  kUmeyama,  // Umeyama's: trace(D S) / variance of the source (evo's sim3 alignment)
  kHorn,     // Horn's: sum(target' . R source') / sum |R source'|^2 over the centred points; the
             // least-squares scale given the rotation, used by the monocular Sim(3) solver
};

struct PointAlignment {
  Sim3d target_from_source;  // scale 1 with AlignScale::kFixed
  // True when fewer than 2 singular values of the covariance exceed machine epsilon (e.g.
  // collinear points); the result is still returned.
  bool degenerate = false;
};

// Least squares: target ~= c R source + t. Sizes must match and be >= 1 (InputError
// otherwise). With Umeyama's scale, throws InputError when the source points all coincide;
// Horn's scale is then 1.
PointAlignment AlignPoints(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, AlignScale scale);

}  // namespace abslam
