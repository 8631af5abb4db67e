// Trajectory and per-frame statistics files (docs/formats.md#trajtxt and #statscsv).
// TUM lines: "timestamp_s tx ty tz qx qy qz qw" with the pose world_from_camera.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam {

struct StampedPose {
  int64_t timestamp_ns = 0;
  Rigid3d world_from_cam;
};

// Written atomically; timestamps in seconds with 9 decimals, pose with 9 decimals.
void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose>& poses);
std::string TumTrajectoryText(const std::vector<StampedPose>& poses);  // the file's content

// Reads a TUM trajectory ('#' comments allowed); timestamps parsed exactly to nanoseconds.
// Throws InputError naming the file and line on a malformed line.
std::vector<StampedPose> ReadTumTrajectory(const std::filesystem::path& path);

// One row per input frame. Column order is docs/formats.md#statscsv, then map_id and any extras.
struct FrameStats {
  int64_t timestamp_ns = 0;
  std::string state;  // init | ok | lost | relocalized
  int n_features = 0, n_orb_matches = 0, n_flow_matches = 0, n_inliers = 0, flow_budget = 0;
  int map_points = 0, keyframes = 0;
  double track_ms = 0.0;
  int map_id = 0;
  double track_cpu_ms = 0.0;  // the tracking thread's CPU time for the frame (timing sidecar only)
  // The frame's ORB extraction, wall and CPU ms (timing sidecar only): in place on the tracking
  // thread, or on the thread that extracted it ahead. 0 for a skipped frame.
  double extract_ms = 0.0, extract_cpu_ms = 0.0;
};

// Header: docs/formats.md#statscsv columns then map_id; timestamp in seconds (9 decimals), track_ms
// with 3 decimals. Written atomically. With `timings` false the track_ms cells are left empty, so
// that the file depends on the input alone (`run --deterministic`); the timings then go to the
// sidecar below.
void WriteStatsCsv(const std::filesystem::path& path, const std::vector<FrameStats>& rows,
                   bool timings = true);
std::string StatsCsvText(const std::vector<FrameStats>& rows, bool timings = true);

// The timing sidecar of a STATS file: STATS.csv -> STATS.timing.csv. Columns
// `timestamp,track_ms,track_cpu_ms,extract_ms,extract_cpu_ms` (wall and thread-CPU milliseconds, 3
// decimals), one row per input frame in STATS order. It is the one output of a --deterministic run
// that differs between runs.
std::filesystem::path TimingSidecarPath(const std::filesystem::path& stats_path);
std::string TimingCsvText(const std::vector<FrameStats>& rows);

// Throws InputError naming `path` (and `what`, e.g. "-o") unless a file can be created there:
// its folder exists and takes a new file, and `path` is not a folder. Probes with a temporary
// sibling that is removed again; `path` itself is not touched. Call before long work.
void CheckWritable(const std::filesystem::path& path, const std::string& what);

// Several outputs, all or nothing: every content goes to a temporary sibling first; only when
// all are written are they renamed onto their paths. On failure the temporaries are removed,
// no final path is touched, and InputError names the path that failed.
void WriteFilesAtomic(const std::vector<std::pair<std::filesystem::path, std::string>>& files);

}  // namespace abslam
