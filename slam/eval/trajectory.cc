// TUM trajectory reading: tolerant of separators and order, strict about values.
#include "slam/eval/trajectory.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <sstream>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam::eval {
namespace {

bool IsSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSeparator(line[i])) ++i;
    if (i >= line.size()) break;
    size_t j = i;
    while (j < line.size() && !IsSeparator(line[j])) ++j;
    fields.push_back(line.substr(i, j - i));
    i = j;
  }
  return fields;
}

std::string Where(const std::string& name, size_t line_number) {
  return name + ":" + std::to_string(line_number) + ": ";
}

double ParseField(const std::string& field, const std::string& name, size_t line_number,
                  int column) {
  static const char* kColumns[] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  if (end == field.c_str() || *end != '\0') {
    throw InputError(Where(name, line_number) + "field " + kColumns[column] + " '" + field +
                     "' is not a number");
  }
  if (!std::isfinite(value)) {
    throw InputError(Where(name, line_number) + "field " + kColumns[column] + " is " + field +
                     " (expected a finite number)");
  }
  return value;
}

}  // namespace

void Trajectory::Add(double timestamp_s, const Rigid3d& pose) {
  timestamps_s.push_back(timestamp_s);
  world_from_cam.push_back(pose);
}

void Trajectory::Sort() {
  std::vector<size_t> order(size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return timestamps_s[a] < timestamps_s[b]; });
  std::vector<double> stamps;
  std::vector<Rigid3d> poses;
  stamps.reserve(size());
  poses.reserve(size());
  for (size_t k : order) {
    if (!stamps.empty() && stamps.back() == timestamps_s[k]) {
      std::ostringstream msg;
      msg.precision(17);
      msg << name << ": timestamp " << timestamps_s[k] << " appears twice";
      throw InputError(msg.str());
    }
    stamps.push_back(timestamps_s[k]);
    poses.push_back(world_from_cam[k]);
  }
  timestamps_s = std::move(stamps);
  world_from_cam = std::move(poses);
}

Trajectory ParseTumTrajectory(const std::string& text, const std::string& name) {
  Trajectory trajectory;
  trajectory.name = name;
  std::vector<size_t> line_of_pose;
  std::vector<std::string> stamp_text;
  size_t line_number = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t stop = text.find('\n', start);
    if (stop == std::string::npos) stop = text.size();
    const std::string line = text.substr(start, stop - start);
    start = stop + 1;
    ++line_number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.size() != 8) {
      throw InputError(Where(name, line_number) + "expected 8 fields " +
                       "(timestamp tx ty tz qx qy qz qw), found " + std::to_string(fields.size()));
    }
    double v[8];
    for (int c = 0; c < 8; ++c) v[c] = ParseField(fields[c], name, line_number, c);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // w, x, y, z
    if (!(q.norm() > 1e-12)) {
      throw InputError(Where(name, line_number) + "quaternion (qx qy qz qw) is zero");
    }
    trajectory.Add(v[0], Rigid3d(q, Eigen::Vector3d(v[1], v[2], v[3])));
    line_of_pose.push_back(line_number);
    stamp_text.push_back(fields[0]);
  }
  // Duplicate timestamps are reported with both line numbers.
  std::vector<size_t> order(trajectory.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return trajectory.timestamps_s[a] < trajectory.timestamps_s[b];
  });
  for (size_t k = 1; k < order.size(); ++k) {
    if (trajectory.timestamps_s[order[k]] == trajectory.timestamps_s[order[k - 1]]) {
      const size_t a = std::min(line_of_pose[order[k]], line_of_pose[order[k - 1]]);
      const size_t b = std::max(line_of_pose[order[k]], line_of_pose[order[k - 1]]);
      throw InputError(Where(name, b) + "duplicate timestamp " + stamp_text[order[k]] +
                       " (also on line " + std::to_string(a) + ")");
    }
  }
  trajectory.Sort();
  return trajectory;
}

Trajectory ReadTumTrajectory(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(path.string() + ": trajectory file not found");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path.string() + ": is a folder, expected a TUM trajectory file");
  }
  return ParseTumTrajectory(ReadFileToString(path), path.string());
}

double PathLength(const Trajectory& trajectory) {
  double length = 0.0;
  for (size_t i = 1; i < trajectory.size(); ++i) {
    length +=
        (trajectory.world_from_cam[i].translation - trajectory.world_from_cam[i - 1].translation)
            .norm();
  }
  return length;
}

double PathLengthBetween(const Trajectory& trajectory, double begin_s, double end_s) {
  double length = 0.0;
  const Eigen::Vector3d* previous = nullptr;
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const double t = trajectory.timestamps_s[i];
    if (t < begin_s || t > end_s) continue;
    const Eigen::Vector3d& p = trajectory.world_from_cam[i].translation;
    if (previous) length += (p - *previous).norm();
    previous = &p;
  }
  return length;
}

double MedianTimeStep(const std::vector<double>& timestamps_s) {
  if (timestamps_s.size() < 2) return 0.0;
  std::vector<double> steps;
  steps.reserve(timestamps_s.size() - 1);
  for (size_t i = 1; i < timestamps_s.size(); ++i)
    steps.push_back(timestamps_s[i] - timestamps_s[i - 1]);
  const size_t mid = steps.size() / 2;
  std::nth_element(steps.begin(), steps.begin() + mid, steps.end());
  return steps[mid];
}

}  // namespace abslam::eval
