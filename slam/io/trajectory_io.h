// Trajectory and per-frame statistics files (SPEC.md section 4).
// TUM lines: "timestamp_s tx ty tz qx qy qz qw" with the pose world_from_camera.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam {

struct StampedPose {
  int64_t timestamp_ns = 0;
  Rigid3d world_from_cam;
};

// Written atomically; timestamps in seconds with 9 decimals, pose with 9 decimals.
void WriteTumTrajectory(const std::filesystem::path& path, const std::vector<StampedPose>& poses);

// Reads a TUM trajectory ('#' comments allowed); timestamps parsed exactly to nanoseconds.
// Throws InputError naming the file and line on a malformed line.
std::vector<StampedPose> ReadTumTrajectory(const std::filesystem::path& path);

// One row per input frame. Column order is SPEC.md section 4, then map_id and any extras.
struct FrameStats {
  int64_t timestamp_ns = 0;
  std::string state;  // init | ok | lost | relocalized
  int n_features = 0, n_orb_matches = 0, n_flow_matches = 0, n_inliers = 0, flow_budget = 0;
  int map_points = 0, keyframes = 0;
  double track_ms = 0.0;
  int map_id = 0;
};

// Header: SPEC.md section 4 columns then map_id; timestamp in seconds (9 decimals), track_ms with
// 3 decimals. Written atomically.
void WriteStatsCsv(const std::filesystem::path& path, const std::vector<FrameStats>& rows);

}  // namespace abslam
