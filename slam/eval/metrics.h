// Error statistics, RPE pair selection and the relative pose error, as evo computes them
// (docs/evaluation.md). Translations in the poses' units, rotations in radians unless named _deg.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam::eval {

// evo's statistics over one error list; std is the population std (ddof 0), median the numpy
// median (mean of the two middle values for an even count). All zero when count == 0.
struct ErrorStats {
  size_t count = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0, sse = 0.0;
};
ErrorStats ComputeStats(const std::vector<double>& values);

enum class DeltaUnit { kFrames, kMetres };

// evo's id_pairs_from_delta without --all_pairs, on the (aligned) estimate poses in matched order.
// kFrames: delta is a whole number >= 1; start indices 0, d, 2d, ... and consecutive pairs.
// kMetres: accumulate step lengths; record the index each time the sum reaches >= delta and reset
// the sum to 0; consecutive recorded indices form the pairs.
std::vector<std::pair<size_t, size_t>> SelectRpePairs(const std::vector<Rigid3d>& world_from_est,
                                                      double delta, DeltaUnit unit);

// E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j), Q ground truth, P (aligned) estimate.
Rigid3d RelativePoseError(const Rigid3d& world_from_gt_i, const Rigid3d& world_from_gt_j,
                          const Rigid3d& world_from_est_i, const Rigid3d& world_from_est_j);

// Rotation angle in radians, in [0, pi], accurate for small angles (atan2 form).
double RotationAngleRad(const Eigen::Quaterniond& rotation);

}  // namespace abslam::eval
