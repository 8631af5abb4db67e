// The ORB-SLAM3AB flow path (paper section II) and the gate that switches it on (docs/tracking.md,
// "the flow gate"). TrackOnDemand decides per frame: ORB-SLAM3's motion-model step when its
// projection matches look healthy, else the flow path, which then stays on until ORB is calm
// for a few frames in a row. The flow path tracks up to FlowBudget::budget() of the last frame's
// map-point keypoints by KLT into the current frame (seeded with the motion-model prediction),
// snaps the tracks to ORB keypoints or keeps them flow-only, rejects outliers (orientation
// histogram, PnP RANSAC), fuses the survivors with ORB's projection matches (one observation
// per point and per keypoint, the lower reprojection error wins) and optimises the pose on the
// union. Measured pixels for KLT, undistorted for geometry.
#pragma once

#include <optional>
#include <vector>

#include "slam/map/frame.h"
#include "slam/match/flow_budget.h"
#include "slam/match/flow_matcher.h"
#include "slam/tracking/flow_gate.h"
#include "slam/tracking/motion_model.h"
#include "slam/tracking/track_output.h"
#include "slam/tracking/tracking_options.h"

namespace abslam {

class MapPoint;

class FlowPath {
 public:
  // flow: the KLT matcher (owned by the Tracker, never nullptr here).
  FlowPath(const FlowPathOptions& options, const FlowBudgetOptions& budget, uint64_t seed,
           const PinholeCamera& camera, FlowMatcher* flow);

  // What a frame is tracked against: the last frame and the motion model (the prediction may be
  // turned by the measured image shift), the local map's points (Flow.localPoints) and the
  // number of keyframes of the active map.
  struct Context {
    MotionModel* motion = nullptr;
    const std::vector<MapPoint*>* local_points = nullptr;
    int map_keyframes = 0;
  };
  // The gate: ORB's motion-model step when it is healthy, else the flow path. The motion model
  // must have a motion and a last pose.
  bool TrackOnDemand(Frame* frame, TrackOutput* out, const Context& context);
  // The first frame after initialisation or relocalisation has no motion: the flow path from a
  // zero-motion prior (KLT needs no prior within its pyramid's reach); on success the flow path
  // stays on.
  bool TrackFromRest(Frame* frame, TrackOutput* out, const Context& context);

  // The least matches of a healthy ORB step (Flow.gateMin).
  int gate_min() const { return options_.gate.min; }
  // True while flow seeds should be planted at new keyframes: the flow path is on (always, when
  // the gate is off).
  bool Shaken() const { return !options_.gate.on_demand || gate_.active(); }
  int budget() const { return budget_.budget(); }
  // A new map: the gate off, the budget back to its start.
  void Reset();

 private:
  // Candidates of the flow path (steps 1-2): keypoint of the last frame (-1 = a local-map point
  // projected into it), its point, position (measured) and ranking score.
  struct Candidates {
    std::vector<int> index;
    std::vector<MapPoint*> point;
    std::vector<cv::Point2f> uv;
    std::vector<float> score;
  };
  // A KLT track turned into a 2D-3D pair.
  struct Pair {
    int last_index;  // keypoint in the last frame; -1 = a local-map point projected into it
    MapPoint* point;
    int keypoint;           // snapped current keypoint, -1 = flow-only
    cv::Point2f uv;         // tracked (measured) position
    Eigen::Vector2d uv_un;  // undistorted position used for geometry
  };

  // flow_path.cc: the gate's ORB trial on a copy of the frame; true (frame tracked) when it is good
  // enough.
  bool TryOrb(Frame* frame, TrackOutput* out, const Context& context, bool* shift_checked);
  // Turns the motion model's rotation to the measured global image shift (Flow.shiftTolerance)
  // when ORB's projection search agrees. n_plain: that search's matches with the current motion
  // if already run (< 0: run it here). Returns true when turned; `turned`, if given, then holds
  // the frame after the search with the turned motion and *n_turned its matches.
  bool TurnByImageShift(const Frame& frame, MotionModel* motion, int n_plain = -1,
                        Frame* turned = nullptr, int* n_turned = nullptr);
  int NumCandidates(const Frame& last) const;

  // flow_path_track.cc: the flow path's steps.
  bool Track(Frame* frame, TrackOutput* out, const Context& context);
  int ChainOf(const Frame& last, int i) const;
  Candidates SelectCandidates(const Frame& last, const Context& context) const;
  void AddLocalMapCandidates(const Frame& last, const std::vector<MapPoint*>& local_points,
                             Candidates* c) const;
  std::vector<FlowMatch> TrackCandidates(const Candidates& c, const Rigid3d& predicted,
                                         const Frame& frame, std::vector<int>* query_cand) const;
  std::vector<Pair> SnapTracks(const std::vector<FlowMatch>& tracks,
                               const std::vector<int>& query_cand, const Candidates& c,
                               const Frame& frame) const;
  void CheckRotation(const Frame& last, const Frame& frame, std::vector<Pair>* pairs) const;
  std::optional<Rigid3d> RejectByPnp(std::vector<Pair>* pairs) const;
  int SearchOrb(Frame* frame, const Frame& last, bool from_flow_pose) const;
  int Fuse(Frame* frame, const Frame& last, const std::vector<Pair>& pairs,
           const Rigid3d& ref_pose);

  FlowPathOptions options_;
  uint64_t seed_;
  PinholeCamera camera_;
  FlowMatcher* flow_;
  FlowBudget budget_;
  FlowGate gate_;
  // Per keypoint of the frame `chain_frame_`: frames in a row it has been a flow-only
  // observation (0 = an ORB keypoint).
  std::vector<int> chain_;
  EntityId chain_frame_ = 0;
};

}  // namespace abslam
