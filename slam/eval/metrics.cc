// Statistics, pair selection and relative errors following evo core/metrics.py and filters.py.
#include "slam/eval/metrics.h"

#include <algorithm>
#include <cmath>

#include "slam/util/error.h"

namespace abslam::eval {

ErrorStats ComputeStats(const std::vector<double>& values) {
  ErrorStats stats;
  stats.count = values.size();
  if (values.empty()) return stats;
  const double n = static_cast<double>(values.size());
  double sum = 0.0, sse = 0.0;
  for (double v : values) {
    sum += v;
    sse += v * v;
  }
  stats.sse = sse;
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sse / n);
  double var = 0.0;
  for (double v : values) var += (v - stats.mean) * (v - stats.mean);
  stats.std = std::sqrt(var / n);
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  stats.min = sorted.front();
  stats.max = sorted.back();
  const size_t mid = sorted.size() / 2;
  stats.median = sorted.size() % 2 == 1 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  return stats;
}

std::vector<std::pair<size_t, size_t>> SelectRpePairs(const std::vector<Rigid3d>& world_from_est,
                                                      double delta, DeltaUnit unit) {
  std::vector<size_t> ids;
  if (unit == DeltaUnit::kFrames) {
    Require(delta >= 1.0 && std::floor(delta) == delta,
            "--delta with --delta-unit f must be a whole number of frames >= 1, got " +
                std::to_string(delta));
    const size_t step = static_cast<size_t>(delta);
    for (size_t i = 0; i < world_from_est.size(); i += step) ids.push_back(i);
  } else {
    Require(
        delta > 0.0 && std::isfinite(delta),
        "--delta with --delta-unit m must be a positive distance, got " + std::to_string(delta));
    double path = 0.0;
    for (size_t i = 0; i < world_from_est.size(); ++i) {
      if (i > 0) {
        path += (world_from_est[i].translation - world_from_est[i - 1].translation).norm();
      }
      if (path >= delta) {
        ids.push_back(i);
        path = 0.0;
      }
    }
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

Rigid3d RelativePoseError(const Rigid3d& world_from_gt_i, const Rigid3d& world_from_gt_j,
                          const Rigid3d& world_from_est_i, const Rigid3d& world_from_est_j) {
  const Rigid3d gt_i_from_gt_j = world_from_gt_i.Inverse() * world_from_gt_j;
  const Rigid3d est_i_from_est_j = world_from_est_i.Inverse() * world_from_est_j;
  return gt_i_from_gt_j.Inverse() * est_i_from_est_j;
}

double RotationAngleRad(const Eigen::Quaterniond& rotation) {
  const Eigen::Quaterniond q = rotation.normalized();
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

}  // namespace abslam::eval
