// Association and Umeyama alignment, following evo core/sync.py and core/geometry.py.
#include "slam/eval/alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/geometry/point_alignment.h"
#include "slam/util/error.h"

namespace abslam::eval {
namespace {

// numpy argmin(|stamps - query|) over a sorted list: the first index of the minimum.
size_t NearestIndex(const std::vector<double>& stamps, double query) {
  const auto lb = std::lower_bound(stamps.begin(), stamps.end(), query);
  size_t best = static_cast<size_t>(lb - stamps.begin());
  if (best == stamps.size()) best = stamps.size() - 1;
  if (best > 0 && std::abs(stamps[best - 1] - query) <= std::abs(stamps[best] - query)) --best;
  // Rounded differences can tie further left; argmin takes the earliest.
  while (best > 0 && std::abs(stamps[best - 1] - query) == std::abs(stamps[best] - query)) --best;
  return best;
}

}  // namespace

Association AssociateByTimestamp(const std::vector<double>& gt_stamps_s,
                                 const std::vector<double>& est_stamps_s, double max_diff_s,
                                 double est_offset_s) {
  Association association;
  if (gt_stamps_s.empty() || est_stamps_s.empty()) return association;
  const bool est_longer = est_stamps_s.size() > gt_stamps_s.size();
  const std::vector<double>& shorter = est_longer ? gt_stamps_s : est_stamps_s;
  std::vector<double> longer = est_longer ? est_stamps_s : gt_stamps_s;
  // evo shifts the longer list: by +offset when it is the estimate, by -offset when it is GT.
  if (est_offset_s != 0.0) {
    for (double& t : longer) t += est_longer ? est_offset_s : -est_offset_s;
  }
  for (size_t i = 0; i < shorter.size(); ++i) {
    const size_t j = NearestIndex(longer, shorter[i]);
    if (std::abs(longer[j] - shorter[i]) <= max_diff_s) {
      association.gt_index.push_back(est_longer ? i : j);
      association.est_index.push_back(est_longer ? j : i);
    }
  }
  return association;
}

const char* AlignModeName(AlignMode mode) {
  switch (mode) {
    case AlignMode::kSim3:
      return "sim3";
    case AlignMode::kSe3:
      return "se3";
    case AlignMode::kNone:
      return "none";
  }
  return "?";
}

std::optional<AlignMode> ParseAlignMode(const std::string& name) {
  if (name == "sim3") return AlignMode::kSim3;
  if (name == "se3") return AlignMode::kSe3;
  if (name == "none") return AlignMode::kNone;
  return std::nullopt;
}

UmeyamaResult UmeyamaAlign(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, bool with_scale) {
  if (with_scale && !source.empty()) {
    bool spread = false;
    for (const Eigen::Vector3d& p : source) spread = spread || p != source.front();
    Require(spread, "Sim(3) alignment impossible: all estimate positions coincide");
  }
  const PointAlignment a =
      AlignPoints(source, target, with_scale ? AlignScale::kUmeyama : AlignScale::kFixed);
  return {a.target_from_source, a.degenerate};
}

}  // namespace abslam::eval
