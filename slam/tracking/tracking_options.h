// Options of the tracking stage, one struct per part (docs/tracking.md): the Tracker's own, the
// two-view Initializer's, the FlowPath's (gate, KLT candidates, fusion), the FlowSeeds' and the
// LostFrameRecovery's. Every field has a settings key (docs/settings.md, generated from the
// registry in slam/system/settings_registry.cc, which also holds the ranges and the docs).
#pragma once

#include <cstdint>

#include "slam/feature/orb_extractor.h"
#include "slam/match/flow_budget.h"
#include "slam/match/flow_matcher.h"

namespace abslam {

// The two-view start (Flow.assistInit, Flow.initGeometry).
struct InitializerOptions {
  // KLT tracks from the reference frame give the two-view matches when descriptor matching
  // finds fewer.
  bool flow_assist = true;
  // When the geometry from the matches fails (or there are fewer than 100), it is solved again
  // on every live KLT track from the reference, at its sub-pixel position, and the reference is
  // kept while at least 100 tracks live. Calm starts, where the matches succeed, are exactly
  // --mode orb's.
  bool flow_geometry = true;
};

// The gate that decides, per frame, between ORB-SLAM3's motion-model step and the flow path
// (FlowPath::TrackOnDemand). A frame whose ORB projection matches from the constant-velocity
// guess number at least `min` and at least `ratio` of the previous frame's is tracked exactly as
// in --mode orb; otherwise the flow path runs, and stays on until FlowBudgetOptions::calm_frames
// frames in a row have at least `calm_min` ORB matches (and pass the same test).
struct FlowGateOptions {
  bool on_demand = true;  // false: the flow path on every frame
  double ratio = 0.5;
  int min = 30;
  int calm_min = 100;
};

// The flow path itself: KLT candidates, snapping, outlier rejection and fusion with ORB.
struct FlowPathOptions {
  FlowGateOptions gate;
  bool rotation_check = true;  // orientation histogram on snapped tracks (also at init)
  bool flow_only = true;       // tracks that found no ORB keypoint observe at the tracked spot
  // A flow-only observation is tracked on by flow at most this many frames in a row (KLT
  // positions drift when chained; a snap to an ORB keypoint resets the chain).
  int max_chain = 4;
  // Besides the last frame's matches, also track the local-map points that project into the
  // last frame, from their projections (kept only where they snap to an agreeing keypoint).
  bool local_points = false;
  // When the image shift measured by phase correlation and the one the constant-velocity model
  // predicts for the last frame's optical axis differ by more than this, the predicted rotation
  // is turned to agree (kept only when ORB's projection search agrees too).
  double shift_tolerance_px = 8.0;
};

// Flow.triangulate: while the flow path is active, a keyframe's keypoints without map points
// are tracked by KLT up to the next keyframe, where the tracks that end on a keypoint with an
// agreeing descriptor become correspondences for the local mapper to triangulate.
struct FlowSeedOptions {
  bool enabled = true;
  int budget = 150;  // tracks started per keyframe
};

// Flow.recover: once lost, each frame up to `window_s` after the last tracked one is first
// searched from a predicted pose (LostFrameRecovery), before relocalisation.
struct RecoveryOptions {
  bool enabled = true;
  double window_s = 2.0;
  int min_inliers = 40;
};

struct TrackingOptions {
  OrbExtractorOptions extractor;  // ORBextractor.*
  int init_feature_factor = 5;    // features x this during initialisation (ORB-SLAM3's 5)
  double fps = 30.0;              // Camera.fps: max frames between keyframes, reloc windows
  double lost_timeout_s = 3.0;    // RECENTLY_LOST -> LOST after this much time (timestamps)
  uint64_t seed = 0;              // RANSAC seeds (two-view, PnP)
  // AB mode. false is --mode orb: the same code with every flow part off.
  bool flow_enabled = true;
  FlowOptions flow;  // the KLT matcher
  FlowBudgetOptions flow_budget;
  FlowPathOptions flow_path;
  InitializerOptions init;
  FlowSeedOptions seeds;
  RecoveryOptions recovery;
  void Check() const;  // throws InputError naming the key
};

}  // namespace abslam
