// An external system's trajectory file, normalised into one internal trajectory: timestamps in
// seconds on the ground truth's clock, poses world_from_cam with quaternions x y z w. Formats
// tum, euroc_csv and kitti_poses (docs/systems.md); the time unit is given or picked by overlap
// with the ground truth.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "slam/geometry/rigid3.h"
#include "tools/suite/system.h"

namespace abslam::suite {

// The file is there but does not hold a usable trajectory (the message says why and where).
class BadOutput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NormalizedTrajectory {
  std::vector<double> timestamps_s;
  std::vector<Rigid3d> world_from_cam;
  std::string time_unit;  // the unit used: s, ms, us, ns, or "frame index" (kitti_poses)
};

// Reads `file` as `output` describes. `frame_times_s` are the sequence's frame timestamps (for
// kitti_poses: one row per frame, matched by index); `gt_range_s` is the ground truth's first and
// last timestamp (for time_unit auto). Throws BadOutput.
NormalizedTrajectory ReadSystemOutput(const std::filesystem::path& file, const SystemOutput& output,
                                      const std::vector<double>& frame_times_s,
                                      std::pair<double, double> gt_range_s);

// The unit whose scaling of [lo, hi] overlaps the ground truth's range best (intersection over
// union, each range widened by `slack_s`). Throws BadOutput giving the observed range when none
// overlaps.
TimeUnit PickTimeUnit(double lo, double hi, std::pair<double, double> gt_range_s, double slack_s);

// Seconds per unit (s = 1, ns = 1e-9).
double SecondsPerUnit(TimeUnit unit);
std::string TimeUnitName(TimeUnit unit);

// TUM text with full double precision, so that eval reads back the very same numbers.
std::string NormalizedTumText(const NormalizedTrajectory& trajectory);

// The first file in `dir` matching `pattern` (relative, * and ? allowed in each component),
// in name order; empty when none.
std::filesystem::path FindOutput(const std::filesystem::path& dir, const std::string& pattern);

}  // namespace abslam::suite
