#include "slam/io/trajectory_io.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "slam/io/text_util.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam {

namespace {
std::string Fixed9(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.9f", v);
  // "-0.000000000" and "0.000000000" are the same number: write one spelling.
  if (std::string(buffer) == "-0.000000000") return "0.000000000";
  return buffer;
}
}  // namespace

void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose>& poses) {
  WriteFileAtomic(path, TumTrajectoryText(poses));
}

std::string TumTrajectoryText(const std::vector<StampedPose>& poses) {
  std::string out;
  out.reserve(poses.size() * 120);
  for (const StampedPose& pose : poses) {
    const Eigen::Quaterniond q = pose.world_from_cam.rotation.normalized();
    const Eigen::Vector3d& t = pose.world_from_cam.translation;
    out += FormatSeconds(pose.timestamp_ns);
    for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
      out += ' ';
      out += Fixed9(v);
    }
    out += '\n';
  }
  return out;
}

std::vector<StampedPose> ReadTumTrajectory(const std::filesystem::path& path) {
  std::vector<StampedPose> poses;
  for (const NumberedLine& line : ReadLines(path)) {
    const std::string text = Trim(line.text);
    if (text.empty() || text[0] == '#') continue;
    const std::vector<std::string> f = SplitWhitespace(text);
    const std::string where = path.string() + ":" + std::to_string(line.number);
    if (f.size() != 8) throw InputError(where + ": expected 8 fields 't tx ty tz qx qy qz qw'");
    const std::optional<int64_t> ns = ParseSecondsToNs(f[0]);
    double v[7];
    for (int i = 0; i < 7; ++i) {
      const std::optional<double> x = ParseDouble(f[i + 1]);
      if (!x) throw InputError(where + ": '" + f[i + 1] + "' is not a number");
      v[i] = *x;
    }
    if (!ns) throw InputError(where + ": '" + f[0] + "' is not a time in seconds");
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (q.norm() < 1e-6) throw InputError(where + ": zero quaternion");
    poses.push_back({*ns, Rigid3d(q, Eigen::Vector3d(v[0], v[1], v[2]))});
  }
  return poses;
}

void WriteStatsCsv(const std::filesystem::path& path, const std::vector<FrameStats>& rows,
                   bool timings) {
  WriteFileAtomic(path, StatsCsvText(rows, timings));
}

std::string StatsCsvText(const std::vector<FrameStats>& rows, bool timings) {
  std::string out =
      "timestamp,state,n_features,n_orb_matches,n_flow_matches,n_inliers,flow_budget,map_points,"
      "keyframes,track_ms,map_id\n";
  out.reserve(out.size() + rows.size() * 80);
  char buffer[256];
  char ms[32];
  for (const FrameStats& r : rows) {
    ms[0] = '\0';
    if (timings) std::snprintf(ms, sizeof(ms), "%.3f", r.track_ms);
    std::snprintf(buffer, sizeof(buffer), "%s,%s,%d,%d,%d,%d,%d,%d,%d,%s,%d\n",
                  FormatSeconds(r.timestamp_ns).c_str(), r.state.c_str(), r.n_features,
                  r.n_orb_matches, r.n_flow_matches, r.n_inliers, r.flow_budget, r.map_points,
                  r.keyframes, ms, r.map_id);
    out += buffer;
  }
  return out;
}

std::filesystem::path TimingSidecarPath(const std::filesystem::path& stats_path) {
  std::filesystem::path p = stats_path;
  return p.replace_extension(".timing.csv");
}

std::string TimingCsvText(const std::vector<FrameStats>& rows) {
  std::string out = "timestamp,track_ms,track_cpu_ms,extract_ms,extract_cpu_ms\n";
  out.reserve(out.size() + rows.size() * 52);
  char buffer[160];
  for (const FrameStats& r : rows) {
    std::snprintf(buffer, sizeof(buffer), "%s,%.3f,%.3f,%.3f,%.3f\n",
                  FormatSeconds(r.timestamp_ns).c_str(), r.track_ms, r.track_cpu_ms, r.extract_ms,
                  r.extract_cpu_ms);
    out += buffer;
  }
  return out;
}

namespace {

namespace fs = std::filesystem;

fs::path TempSibling(const fs::path& path, const char* tag) {
  return path.parent_path() /
         ("." + path.filename().string() + "." + tag + "-" + std::to_string(::getpid()));
}

fs::path FolderOf(const fs::path& path) {
  return path.parent_path().empty() ? fs::path(".") : path.parent_path();
}

// Writes `content` to `tmp`; false (with `error` set) when the file cannot be written fully.
bool WriteWhole(const fs::path& tmp, const std::string& content, std::string* error) {
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) {
    *error = "cannot create a file in '" + FolderOf(tmp).string() + "'";
    return false;
  }
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) {
    *error = "write failed (disk full?)";
    return false;
  }
  return true;
}

}  // namespace

void CheckWritable(const fs::path& path, const std::string& what) {
  const std::string name = (what.empty() ? "" : what + " ") + path.string();
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(name + ": is a folder, expected a file path");
  const fs::path folder = FolderOf(path);
  if (!fs::is_directory(folder, ec)) {
    throw InputError(name + ": folder '" + folder.string() + "' does not exist" +
                     (fs::exists(folder, ec) ? " (it is a file)" : ""));
  }
  const fs::path probe = TempSibling(path, "probe");
  std::string error;
  const bool ok = WriteWhole(probe, "", &error);
  fs::remove(probe, ec);
  if (!ok) throw InputError(name + ": not writable: " + error);
}

void WriteFilesAtomic(const std::vector<std::pair<fs::path, std::string>>& files) {
  std::vector<fs::path> temps;
  auto cleanup = [&temps] {
    std::error_code ec;
    for (const fs::path& t : temps) fs::remove(t, ec);
  };
  for (const auto& [path, content] : files) {
    temps.push_back(TempSibling(path, "tmp"));
    std::string error;
    if (!WriteWhole(temps.back(), content, &error)) {
      cleanup();
      throw InputError(path.string() + ": " + error);
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    fs::rename(temps[i], files[i].first, ec);
    if (ec) {
      cleanup();  // earlier outputs are complete files already; the rest never appear
      throw InputError(files[i].first.string() + ": cannot write: " + ec.message());
    }
  }
}

}  // namespace abslam
