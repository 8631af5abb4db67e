#include "slam/eval/drift.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "slam/eval/metrics.h"
#include "slam/util/error.h"

namespace abslam::eval {

std::vector<SegmentDrift> SegmentDrifts(const Trajectory& gt, const Trajectory& est,
                                        const EvalResult& result, size_t length) {
  Require(length >= 2, "segments: expected a length of at least 2 pairs");
  const size_t n = result.pair_gt_index.size();
  std::vector<SegmentDrift> out;
  for (size_t first = 0; first + 1 < n;) {
    size_t last = std::min(first + length, n) - 1;
    if (n - 1 - last == 1) last = n - 1;  // a single pair left over joins this segment
    SegmentDrift s;
    s.first_pair = first;
    s.last_pair = last;
    s.begin_s = result.pair_timestamp_s[first];
    s.end_s = result.pair_timestamp_s[last];
    double est_length = 0.0, sse = 0.0;
    for (size_t k = first; k <= last; ++k) {
      sse += result.ate_errors_m[k] * result.ate_errors_m[k];
      if (k == first) continue;
      s.gt_length_m += (result.pair_gt_position[k] - result.pair_gt_position[k - 1]).norm();
      est_length += (result.pair_est_position[k] - result.pair_est_position[k - 1]).norm();
    }
    s.local_scale = s.gt_length_m > 0 ? est_length / s.gt_length_m : 0.0;
    s.ate_rmse_m = std::sqrt(sse / static_cast<double>(last - first + 1));
    const Eigen::Quaterniond& g0 = gt.world_from_cam[result.pair_gt_index[first]].rotation;
    const Eigen::Quaterniond& g1 = gt.world_from_cam[result.pair_gt_index[last]].rotation;
    const Eigen::Quaterniond& e0 = est.world_from_cam[result.pair_est_index[first]].rotation;
    const Eigen::Quaterniond& e1 = est.world_from_cam[result.pair_est_index[last]].rotation;
    const Eigen::Quaterniond error = (g0.conjugate() * g1).conjugate() * (e0.conjugate() * e1);
    s.rotation_drift_deg = RotationAngleRad(error) * 180.0 / M_PI;
    out.push_back(s);
    first = last + 1;
  }
  return out;
}

std::string FormatSegmentTable(const std::vector<SegmentDrift>& segments) {
  std::string out =
      "segment  pairs      time [s]        GT path [m]  local scale  ATE rmse [m]  rot drift "
      "[deg]\n";
  char line[160];
  for (size_t i = 0; i < segments.size(); ++i) {
    const SegmentDrift& s = segments[i];
    std::snprintf(line, sizeof line,
                  "%7zu  %5zu-%-5zu %8.2f-%-8.2f %11.2f  %11.3f  %12.4f  %15.3f\n", i, s.first_pair,
                  s.last_pair, s.begin_s, s.end_s, s.gt_length_m, s.local_scale, s.ate_rmse_m,
                  s.rotation_drift_deg);
    out += line;
  }
  return out;
}

}  // namespace abslam::eval
