// What the tracking stage reports per frame: the outcome (one of four, written to STATS.csv by
// its ToString name), the STATS.csv counters, the new keyframes for mapping, and the frame
// records the trajectory is rebuilt from.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam {

class Map;
class KeyFrame;

// ORB-SLAM3's tracking states (the Tracker's state machine, docs/tracking.md).
enum class TrackState { kNotInitialized, kOk, kRecentlyLost, kLost };

// The outcome of one frame.
enum class FrameOutcome { kInit, kOk, kLost, kRelocalized };

// "init", "ok", "lost", "relocalized": the names STATS.csv carries.
const char* ToString(FrameOutcome outcome);
std::optional<FrameOutcome> ParseFrameOutcome(const std::string& name);
// A frame with a pose: ok or relocalized.
inline bool IsTracked(FrameOutcome o) {
  return o == FrameOutcome::kOk || o == FrameOutcome::kRelocalized;
}

// What one frame produced (STATS.csv row fields and the keyframes for mapping).
struct TrackOutput {
  FrameOutcome state = FrameOutcome::kInit;
  int n_features = 0, n_orb_matches = 0, n_flow_matches = 0, n_inliers = 0, flow_budget = 0;
  double extract_ms = 0.0;               // ORB extraction's share of the frame's tracking time
  double extract_cpu_ms = 0.0;           // the same in the tracking thread's CPU time
  Map* map = nullptr;                    // the map the frame was tracked in (active map)
  std::vector<KeyFrame*> new_keyframes;  // to be processed by mapping, in order
};

// Where a frame sits in the map: the trajectory is rebuilt at the end from these, so that it
// follows the keyframe poses after bundle adjustment (ORB-SLAM3's relative frame poses).
struct FrameRecord {
  int64_t timestamp_ns = 0;
  Map* map = nullptr;
  KeyFrame* reference_kf = nullptr;  // nullptr = not tracked
  Rigid3d cam_from_ref;
};

}  // namespace abslam
