// The loop-closing stage, run after local mapping on every keyframe (docs/loop-closing.md):
// place recognition over the keyframes of the map (slam/place), geometric verification by a
// monocular Sim(3) (RANSAC, Ceres refinement, projection check), a chain of consistent
// detections, then the correction: the current keyframe's neighbourhood moved by the loop
// Sim(3), duplicated points fused, the essential graph optimised over Sim(3) vertices and a
// global bundle adjustment. Takes the keyframe's map mutex itself (slam/map/map.h) and runs in
// the thread that calls it (the mapping thread, or the tracking thread under --deterministic),
// so both runners share one code path.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "slam/loop/sim3_solver.h"
#include "slam/map/map.h"
#include "slam/place/place_index.h"
#include "slam/place/temporal_consistency.h"

namespace abslam::loop {

struct LoopCloserOptions {
  bool enable = true;          // Loop.enable
  int min_map_keyframes = 12;  // the map needs this many keyframes before detection
  int min_keyframe_age = 12;   // Loop.minAge: candidates at least this many keyframe ids older
  int candidates = 3;          // best places verified per keyframe
  int min_votes = 30;          // Loop.minVotes: a place's votes before it is verified
  int min_matches = 20;        // descriptor matches between the keyframes (ORB-SLAM3: 20)
  int min_sim3_inliers = 25;   // Loop.minInliers: after the Sim(3) refinement
  int min_projection_matches = 100;  // Loop.minProjectionMatches: window points found again
  double projection_radius_px = 8.0;
  double fuse_radius_px = 4.0;  // loop fusion into the corrected neighbourhood
  int required_detections = 3;  // Loop.detections: consistent detections before a loop
  // Loop.maxCorrection: the loop Sim(3) may move the current keyframe by at most this fraction
  // of the keyframe path between it and the matched keyframe. Drift grows with the distance
  // travelled; a look-alike place far along the route (repeated facades, tiled road) asks for
  // a jump the size of the path itself.
  double max_correction = 0.3;
  int consistency_gap = 10;        // matched keyframe ids within this of the previous match
  int essential_min_weight = 100;  // covisibility edges of the essential graph
  int essential_iterations = 20;
  bool global_ba = true;  // Loop.globalBA
  int global_ba_iterations = 20;
  place::PlaceIndexOptions index;
  void Check() const;
};

struct LoopEvent {
  int64_t timestamp_ns = 0;
  int map = 0;
  EntityId keyframe = 0, matched_keyframe = 0;
  int inliers = 0, projection_matches = 0;
  double scale = 1.0;  // of the loop Sim(3)
};

struct LoopTimings {
  std::vector<double> query_ms, insert_ms, essential_ms, global_ba_ms;
};

class LoopCloser {
 public:
  explicit LoopCloser(const LoopCloserOptions& options = {});

  // One keyframe that local mapping has finished. abort (may be null) interrupts the global BA,
  // which then leaves the map as the essential graph left it. Returns true when a loop closed.
  bool ProcessKeyFrame(KeyFrame* kf, const std::atomic<bool>* abort = nullptr);

  const std::vector<LoopEvent>& loops() const { return loops_; }
  const LoopTimings& timings() const { return timings_; }
  const LoopCloserOptions& options() const { return options_; }

 private:
  struct Detection {
    KeyFrame* matched = nullptr;
    Sim3d cur_from_matched;
    int inliers = 0;
    double correction = 0;  // the jump of the current keyframe / the path since `matched`
    std::vector<std::pair<int, MapPoint*>> fused;  // keypoint of the current kf -> loop point
  };
  bool Verify(KeyFrame* kf, KeyFrame* candidate, Detection* out) const;
  void CorrectLoop(KeyFrame* kf, const Detection& d, const std::atomic<bool>* abort);
  void GlobalBundleAdjustment(Map* map, const PinholeCamera& camera,
                              const std::atomic<bool>* abort);

  LoopCloserOptions options_;
  place::PlaceIndex index_;
  place::TemporalConsistency consistency_;
  std::map<place::PlaceId, KeyFrame*> keyframes_;
  std::vector<std::pair<KeyFrame*, KeyFrame*>> loop_edges_;
  std::vector<LoopEvent> loops_;
  LoopTimings timings_;
};

}  // namespace abslam::loop
