// Timestamp association and Umeyama alignment as evo does them (docs/evaluation.md).
// Timestamps in seconds; the alignment maps estimate positions onto ground-truth positions
// (gt_from_est), in ground-truth units.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam::eval {

// Matched pairs in evo's order (the order of the shorter list). Pair k is
// (gt_index[k], est_index[k]).
struct Association {
  std::vector<size_t> gt_index;
  std::vector<size_t> est_index;
  size_t size() const { return gt_index.size(); }
};

// evo's associate_trajectories: walks the shorter list (the estimate when both have the same
// length); for each stamp takes the nearest stamp of the other list (the earliest on a tie) and
// keeps the pair when |dt| <= max_diff_s. Not one-to-one. Both lists sorted ascending.
// `est_offset_s` is added to the estimate's stamps (evo --t_offset), applied as evo does.
Association AssociateByTimestamp(const std::vector<double>& gt_stamps_s,
                                 const std::vector<double>& est_stamps_s, double max_diff_s,
                                 double est_offset_s = 0.0);

enum class AlignMode { kSim3, kSe3, kNone };
const char* AlignModeName(AlignMode mode);  // "sim3" | "se3" | "none"
std::optional<AlignMode> ParseAlignMode(const std::string& name);

struct UmeyamaResult {
  Sim3d target_from_source;  // scale 1 unless with_scale
  // True when fewer than 2 singular values of the covariance exceed machine epsilon
  // (e.g. collinear points): evo refuses such input; here the result is still returned.
  bool degenerate = false;
};

// Umeyama (1991) least squares: target ~= c R source + t (slam/geometry/point_alignment.h, with
// Umeyama's scale). Sizes must match and be >= 1.
// Throws InputError when with_scale and the source points all coincide.
UmeyamaResult UmeyamaAlign(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, bool with_scale);

}  // namespace abslam::eval
