// Trajectories for evaluation and the TUM trajectory reader. A TUM line is
// "timestamp tx ty tz qx qy qz qw": timestamp in seconds, the pose world_from_cam with the
// position in the file's units (metres for ground truth, arbitrary for monocular estimates).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam::eval {

// Poses sorted by time, timestamps strictly increasing.
struct Trajectory {
  std::string name;                     // file path or label, used in messages
  std::vector<double> timestamps_s;     // seconds, strictly increasing
  std::vector<Rigid3d> world_from_cam;  // same length as timestamps_s

  size_t size() const { return timestamps_s.size(); }
  bool empty() const { return timestamps_s.empty(); }
  // Adds a pose; call Sort() afterwards if poses were not added in time order.
  void Add(double timestamp_s, const Rigid3d& pose);
  // Sorts by timestamp (stable). Throws InputError naming `name` on a duplicate timestamp.
  void Sort();
};

// Parses TUM text. Accepted: lines starting with '#' (after blanks) and blank lines are skipped;
// fields separated by any run of spaces, tabs or commas; CRLF line ends; poses in any order
// (they are sorted). Errors (InputError, message "NAME:LINE: what"): a line without exactly 8
// fields, a field that is not a number, NaN or infinite values, a zero quaternion, a timestamp
// that appears twice. An input with no pose gives an empty trajectory (not an error here).
Trajectory ParseTumTrajectory(const std::string& text, const std::string& name);

// Reads and parses a TUM file. Throws InputError naming the file when it is missing or unreadable.
Trajectory ReadTumTrajectory(const std::filesystem::path& path);

// Sum of the distances between consecutive positions, in the trajectory's units.
double PathLength(const Trajectory& trajectory);

// The same over the poses stamped within [begin_s, end_s] only (0 when fewer than two are).
double PathLengthBetween(const Trajectory& trajectory, double begin_s, double end_s);

// Median spacing of consecutive timestamps, seconds (0 with fewer than two poses).
double MedianTimeStep(const std::vector<double>& timestamps_s);

}  // namespace abslam::eval
