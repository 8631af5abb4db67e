#include "tools/suite/system_output.h"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace abslam::suite {
namespace fs = std::filesystem;

namespace {

// Splits on runs of blanks and commas.
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool ToNumber(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(*v);
}

struct Row {
  int line = 0;
  std::vector<double> values;
};

// Numeric rows; '#' lines and blank lines are skipped, and so is a header line of words before
// the first row.
std::vector<Row> ReadRows(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw BadOutput(file.string() + ": cannot be read");
  std::vector<Row> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    Row row;
    row.line = n;
    bool numeric = true;
    for (const auto& f : Fields(line)) {
      double v;
      if (!ToNumber(f, &v)) {
        numeric = false;
        break;
      }
      row.values.push_back(v);
    }
    if (!numeric) {
      if (rows.empty()) continue;  // a header
      throw BadOutput(file.string() + ":" + std::to_string(n) + ": not a row of numbers");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

Eigen::Quaterniond Quat(const Row& r, size_t at, bool wxyz, const fs::path& file) {
  const double a = r.values[at], b = r.values[at + 1], c = r.values[at + 2], d = r.values[at + 3];
  Eigen::Quaterniond q = wxyz ? Eigen::Quaterniond(a, b, c, d) : Eigen::Quaterniond(d, a, b, c);
  if (!(q.norm() > 1e-9)) {
    throw BadOutput(file.string() + ":" + std::to_string(r.line) + ": zero quaternion");
  }
  q.normalize();
  return q;
}

}  // namespace

double SecondsPerUnit(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kMs:
      return 1e-3;
    case TimeUnit::kUs:
      return 1e-6;
    case TimeUnit::kNs:
      return 1e-9;
    default:
      return 1.0;
  }
}

std::string TimeUnitName(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kS:
      return "s";
    case TimeUnit::kMs:
      return "ms";
    case TimeUnit::kUs:
      return "us";
    case TimeUnit::kNs:
      return "ns";
    default:
      return "auto";
  }
}

TimeUnit PickTimeUnit(double lo, double hi, std::pair<double, double> gt, double slack_s) {
  TimeUnit best = TimeUnit::kAuto;
  double best_score = 0.0;
  for (TimeUnit u : {TimeUnit::kS, TimeUnit::kMs, TimeUnit::kUs, TimeUnit::kNs}) {
    const double k = SecondsPerUnit(u);
    const double a0 = lo * k - slack_s, a1 = hi * k + slack_s;
    const double b0 = gt.first - slack_s, b1 = gt.second + slack_s;
    const double inter = std::min(a1, b1) - std::max(a0, b0);
    if (inter <= 0) continue;
    const double score = inter / (std::max(a1, b1) - std::min(a0, b0));
    if (score > best_score) {
      best_score = score;
      best = u;
    }
  }
  if (best == TimeUnit::kAuto) {
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "time_unit auto: timestamps %.9g .. %.9g overlap the ground truth (%.9g .. "
                  "%.9g s) in none of s, ms, us, ns",
                  lo, hi, gt.first, gt.second);
    throw BadOutput(buf);
  }
  return best;
}

NormalizedTrajectory ReadSystemOutput(const fs::path& file, const SystemOutput& output,
                                      const std::vector<double>& frame_times_s,
                                      std::pair<double, double> gt_range_s) {
  const std::vector<Row> rows = ReadRows(file);
  if (rows.empty()) throw BadOutput(file.string() + ": no poses");
  NormalizedTrajectory t;
  if (output.format == OutputFormat::kKittiPoses) {
    if (rows.size() != frame_times_s.size()) {
      throw BadOutput(file.string() + ": " + std::to_string(rows.size()) +
                      " rows for a sequence of " + std::to_string(frame_times_s.size()) +
                      " frames (kitti_poses has one row per frame)");
    }
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      if (r.values.size() != 12) {
        throw BadOutput(file.string() + ":" + std::to_string(r.line) + ": expected 12 numbers (" +
                        "3x4 world_from_cam, row-major), got " + std::to_string(r.values.size()));
      }
      Eigen::Matrix3d rot;
      Eigen::Vector3d pos;
      for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 3; ++x) rot(y, x) = r.values[y * 4 + x];
        pos(y) = r.values[y * 4 + 3];
      }
      Eigen::Quaterniond q(rot);
      if (!(std::abs(rot.determinant() - 1.0) < 1e-3)) {
        throw BadOutput(file.string() + ":" + std::to_string(r.line) + ": not a rotation");
      }
      t.timestamps_s.push_back(frame_times_s[i]);
      t.world_from_cam.emplace_back(q.normalized(), pos);
    }
    t.time_unit = "frame index";
    return t;
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const Row& r : rows) {
    const size_t want = 8;
    const bool ok =
        output.format == OutputFormat::kTum ? r.values.size() == want : r.values.size() >= want;
    if (!ok) {
      throw BadOutput(file.string() + ":" + std::to_string(r.line) + ": expected " +
                      (output.format == OutputFormat::kTum ? "8" : "at least 8") +
                      " numbers (timestamp, position, quaternion), got " +
                      std::to_string(r.values.size()));
    }
    lo = std::min(lo, r.values[0]);
    hi = std::max(hi, r.values[0]);
  }
  TimeUnit unit = output.time_unit;
  if (unit == TimeUnit::kAuto) {
    double slack = 0.0;
    if (frame_times_s.size() > 1) {
      slack = (frame_times_s.back() - frame_times_s.front()) / (frame_times_s.size() - 1);
    }
    unit = PickTimeUnit(lo, hi, gt_range_s, slack);
  }
  t.time_unit = TimeUnitName(unit);
  const double k = SecondsPerUnit(unit);
  std::vector<std::pair<double, Rigid3d>> poses;
  for (const Row& r : rows) {
    const Eigen::Vector3d pos(r.values[1], r.values[2], r.values[3]);
    poses.emplace_back(r.values[0] * k, Rigid3d(Quat(r, 4, output.wxyz, file), pos));
  }
  std::stable_sort(poses.begin(), poses.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < poses.size(); ++i) {
    if (i > 0 && poses[i].first == poses[i - 1].first) {
      continue;  // a repeated stamp: the first pose counts
    }
    t.timestamps_s.push_back(poses[i].first);
    t.world_from_cam.push_back(poses[i].second);
  }
  return t;
}

std::string NormalizedTumText(const NormalizedTrajectory& t) {
  std::string out = "# timestamp tx ty tz qx qy qz qw (normalised by abslam suite)\n";
  char buf[400];
  for (size_t i = 0; i < t.timestamps_s.size(); ++i) {
    const Rigid3d& p = t.world_from_cam[i];
    std::snprintf(buf, sizeof(buf), "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  t.timestamps_s[i], p.translation.x(), p.translation.y(), p.translation.z(),
                  p.rotation.x(), p.rotation.y(), p.rotation.z(), p.rotation.w());
    out += buf;
  }
  return out;
}

fs::path FindOutput(const fs::path& dir, const std::string& pattern) {
  std::vector<fs::path> current = {dir};
  for (const auto& part : fs::path(pattern)) {
    const std::string p = part.string();
    std::vector<fs::path> next;
    for (const auto& d : current) {
      if (p.find_first_of("*?[") == std::string::npos) {
        if (fs::exists(d / p)) next.push_back(d / p);
        continue;
      }
      std::error_code ec;
      if (!fs::is_directory(d, ec)) continue;
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(d, ec)) {
        if (::fnmatch(p.c_str(), e.path().filename().c_str(), FNM_PERIOD) == 0) {
          found.push_back(e.path());
        }
      }
      std::sort(found.begin(), found.end());
      next.insert(next.end(), found.begin(), found.end());
    }
    current = std::move(next);
  }
  for (const auto& f : current) {
    if (fs::is_regular_file(f)) return f;
  }
  return {};
}

}  // namespace abslam::suite
