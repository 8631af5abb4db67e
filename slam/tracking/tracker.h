// The per-frame tracking stage of ORB-SLAM3 monocular (reference/orbslam3.md section 3) with
// the ORB-SLAM3AB optical-flow path (issue 5): initialisation, motion model (or flow + ORB
// fusion in AB mode), reference keyframe, local map, relocalisation, keyframe decision.
// Poses are cam_from_world in the active map's frame; timestamps in ns; pixels undistorted.
// Lock policy: map.h. Tracking never includes mapping; new keyframes are handed out in
// TrackOutput and the system passes them to the mapping stage.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slam/feature/orb_extractor.h"
#include "slam/map/map.h"
#include "slam/match/flow_budget.h"
#include "slam/match/flow_matcher.h"

namespace abslam {

struct TrackingOptions {
  OrbExtractorOptions extractor;  // nFeatures etc. (settings ORBextractor.*)
  int init_feature_factor = 5;    // 5x features during initialisation (ORB-SLAM3; ORB-SLAM2 used 2)
  double fps = 30.0;              // Camera.fps: max frames between keyframes, reloc windows
  double lost_timeout_s = 3.0;    // RECENTLY_LOST -> LOST after this much time (timestamps)
  uint64_t seed = 0;              // RANSAC seeds (two-view, PnP)
  // AB mode (issue 5). flow_enabled = false is --mode orb: the same code with the flow path off.
  bool flow_enabled = true;
  FlowOptions flow;
  FlowBudgetOptions flow_budget;
  bool flow_rotation_check = true;  // Flow.rotationCheck
  bool flow_init = true;            // Flow.assistInit: KLT tracks for the two-view matches
  // Flow.initGeometry: when the two-view geometry from the matches fails (or there are fewer
  // than 100), it is solved again on every live KLT track from the reference, at its sub-pixel
  // position (a snapped keypoint lies up to Flow.snapRadius off), and the reference is kept while
  // at least 100 tracks live. Each triangulated track is observed at its keypoint when their
  // descriptors agree, otherwise (Flow.flowOnly) at the tracked position. Calm starts, where the
  // matches succeed, are exactly --mode orb's.
  bool flow_init_geometry = true;
  // Flow.shiftTolerance: when the image shift measured by phase correlation (Flow.globalShift)
  // and the one the constant-velocity model predicts for the last frame's optical axis differ by
  // more than this, the predicted rotation is turned to agree before ORB and KLT use it.
  double flow_shift_tolerance_px = 8.0;
  // Flow.recover / Flow.recoverSeconds / Flow.recoverInliers: once lost, each frame up to
  // recoverSeconds after the last tracked one is first searched from a predicted pose, before
  // relocalisation: the last tracked pose, moved on by its velocity's translation for every
  // frame since and turned by the image shift between that frame and this one
  // (Flow.globalShift). Accepted with recoverInliers inliers after a wide and two narrower
  // projection searches of its local map. A shaken camera loses single frames to blur;
  // relocalising against keyframes fails while the view stays blurred or turned, and the
  // prediction bridges the gap.
  bool flow_recover = true;
  double flow_recover_s = 2.0;
  int flow_recover_min_inliers = 40;
  // Flow.flowOnly: keep tracks that found no ORB keypoint as observations at the tracked spot.
  bool flow_only = true;
  // Flow.maxChain: a flow-only observation is tracked on by flow at most this many frames in a
  // row (KLT positions drift when chained; a snap to an ORB keypoint resets the chain).
  int flow_max_chain = 4;
  // Flow.localPoints (off): besides the last frame's matches, also track the local-map points
  // that project into the last frame, from their projections (kept only where they snap to a
  // keypoint with agreeing descriptors). Measured 2026-12-12, completion: snowy day --seed 1
  // 0.714 -> 0.990 and shaken KITTI 6 deg s0 0.225 -> 0.344, but snowy day --seed 0
  // 0.998 -> 0.484 and KITTI 6 deg s1 0.900 -> 0.519; not a net gain yet.
  bool flow_local_points = false;
  // Flow.onDemand: the flow path runs only while ORB tracking is in trouble (the paper: flow
  // points "only with significant camera shake"). A frame whose ORB projection matches from the
  // constant-velocity guess number at least flow_gate_min and at least flow_gate_ratio of the
  // previous frame's is tracked exactly as in --mode orb; otherwise the flow path runs, and stays
  // on until flow_budget.calm_frames frames in a row have ORB matches at the budget's comfort
  // level (shortage_threshold + comfort_margin). 0 = flow on every frame.
  bool flow_on_demand = true;
  double flow_gate_ratio = 0.5;  // Flow.gateRatio
  int flow_gate_min = 30;        // Flow.gateMin
  int flow_calm_min = 100;       // Flow.calmMin: ORB matches that count as calm while active
  // Flow.triangulate: while the flow path is active, a keyframe's keypoints that have no map
  // point are tracked by KLT frame to frame up to the next keyframe, where the tracks that end on
  // a keypoint with an agreeing descriptor become correspondences for the local mapper to
  // triangulate (besides its epipolar ORB search, whose descriptors blur apart under shake).
  bool flow_triangulate = true;
  // Flow.seedBudget: tracks started per keyframe. 150 completed the same 16 shaken and scenario
  // runs as 300 and 500, at 14.8 instead of 16.7 ms CPU per frame (11.3 without; shake 3).
  int flow_seed_budget = 150;
  void Check() const;  // throws InputError naming the key
};

enum class TrackState { kNotInitialized, kOk, kRecentlyLost, kLost };

// What one frame produced (STATS.csv row fields and the keyframes for mapping).
struct TrackOutput {
  std::string state = "init";  // init | ok | lost | relocalized
  int n_features = 0, n_orb_matches = 0, n_flow_matches = 0, n_inliers = 0, flow_budget = 0;
  double extract_ms = 0.0;               // ORB extraction's share of the frame's tracking time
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

class Tracker {
 public:
  // mapping_idle: true when the mapping stage accepts a keyframe now (ORB-SLAM's
  // AcceptKeyFrames). interrupt_mapping: asks mapping to abort its bundle adjustment.
  Tracker(const TrackingOptions& options, const PinholeCamera& camera, Atlas* atlas,
          std::function<bool()> mapping_idle, std::function<void()> interrupt_mapping);
  ~Tracker();

  // One input image (grey or colour; rgb as Camera.RGB). Timestamps strictly increasing.
  TrackOutput Track(const cv::Mat& image, int64_t timestamp_ns, bool rgb = false);
  // A prepared frame: keypoints (measured pixels) and descriptors from any source, e.g. a
  // simulator's ground-truth correspondences. The flow path is unavailable for such frames.
  TrackOutput TrackKeypoints(std::vector<cv::KeyPoint> keypoints, cv::Mat descriptors,
                             int64_t timestamp_ns);
  // A frame that could not be read: recorded as not tracked; the flow chain is broken.
  TrackOutput SkipFrame(int64_t timestamp_ns);

  TrackState state() const { return state_; }
  const std::vector<FrameRecord>& records() const { return records_; }

 private:
  // tracker.cc
  void StartNewMapIfLost(int64_t timestamp_ns);
  Frame MakeFrame(const cv::Mat& grey, int64_t timestamp_ns);
  TrackOutput TrackPrepared(Frame* frame);
  void TrackFrame(Frame* frame, TrackOutput* out);
  bool TrackReferenceKeyFrame(Frame* frame, TrackOutput* out);
  bool TrackWithMotionModel(Frame* frame, TrackOutput* out);
  // ORB-SLAM3's motion-model projection search: pose = velocity * last pose, map points
  // cleared, then projection matches against the last frame within `th` pixels (x scale).
  // Returns the number of matches. Shared by TrackWithMotionModel and the AB trial step.
  int MotionModelSearch(Frame* frame, double th);
  // AB mode with no velocity: TrackReferenceKeyFrame when it keeps >= Flow.gateMin points,
  // else the flow path from a zero-motion prior.
  bool TrackReferenceKeyFrameOrFlow(Frame* frame, TrackOutput* out);
  static constexpr double kMotionModelTh = 15.0;  // monocular window
  bool TrackLocalMap(Frame* frame, TrackOutput* out);
  void UpdateLocalKeyFrames(Frame* frame);
  void UpdateLocalPoints(Frame* frame);
  void SearchLocalPoints(Frame* frame);
  bool NeedNewKeyFrame(const Frame& frame) const;
  KeyFrame* CreateNewKeyFrame(Frame* frame);
  void UpdateLastFrame();
  int DiscardOutliers(Frame* frame);
  void CheckReplacedInLastFrame();
  void Record(const Frame& frame, bool tracked);
  // tracker_init.cc
  void Initialize(Frame* frame, TrackOutput* out);
  enum class InitAttempt { kNoGeometry, kTooWeak, kInitialised };
  // Two-view reconstruction against the reference from the matches, or (from_tracks) from the
  // live KLT tracks at their positions; on success the initial map. kTooWeak: the map was made
  // and refused (the reference is gone).
  InitAttempt TryInitialize(Frame* frame, std::vector<int>* matches12, bool from_tracks,
                            TrackOutput* out);
  bool CreateInitialMap(Frame* frame, const std::vector<int>& matches12,
                        const std::vector<Eigen::Vector3d>& p_in_cam1,
                        const std::vector<bool>& triangulated, const Rigid3d& cam2_from_cam1,
                        TrackOutput* out);
  int FlowInitMatches(Frame* frame, std::vector<int>* matches12);
  int LiveInitTracks() const;
  void AttachTrackObservations(Frame* frame, const std::vector<int>& index1,
                               const std::vector<bool>& triangulated, std::vector<int>* matches12);
  void ResetInitialization();
  // tracker_reloc.cc
  bool Relocalize(Frame* frame, TrackOutput* out);
  // tracker_recover.cc (Flow.recover): the lost frame searched from the anchor's prediction.
  bool RecoverFromAnchor(Frame* frame, TrackOutput* out);
  void KeepAnchor(const Frame& frame);
  // tracker_flow.cc
  bool TrackWithFlow(Frame* frame, TrackOutput* out);
  // Flow candidates beyond the last frame's matches: local-map points projected into it.
  void AddLocalMapCandidates(const Frame& last, std::vector<int>* cand_index,
                             std::vector<MapPoint*>* cand_point, std::vector<cv::Point2f>* cand_uv,
                             std::vector<float>* cand_score) const;
  // AB mode: ORB first when the flow is idle, the flow path when ORB is in trouble.
  bool TrackWithFlowOnDemand(Frame* frame, TrackOutput* out);
  // Turns velocity_'s rotation to the measured global image shift (Flow.shiftTolerance) when
  // ORB's projection search agrees. n_plain: that search's matches with the current velocity
  // if already run (< 0: run it here). Returns true when turned; `turned`, if given, then holds
  // the frame after the search with the turned velocity and *n_turned its matches.
  bool CorrectVelocityByImageShift(const Frame& frame, int n_plain = -1, Frame* turned = nullptr,
                                   int* n_turned = nullptr);
  bool OrbHealthy(int n_orb_matches, int n_features) const;
  int NumFlowCandidates() const;
  // Flow.triangulate: carries the seeds from the last frame into `frame` (tracked, pose set).
  void AdvanceSeeds(const Frame& frame);
  // At a new keyframe: the seeds that end on its keypoints become kf->flow_links, then new seeds
  // start from its keypoints without map points (only while the flow path is active).
  void LinkAndPlantSeeds(const Frame& frame, KeyFrame* kf);

  TrackingOptions options_;
  PinholeCamera camera_;
  ImageBounds bounds_;
  std::shared_ptr<const ScalePyramid> pyramid_;
  Atlas* atlas_;
  Map* map_ = nullptr;  // active map
  std::function<bool()> mapping_idle_;
  std::function<void()> interrupt_mapping_;
  std::unique_ptr<OrbExtractor> extractor_, init_extractor_;
  std::unique_ptr<FlowMatcher> flow_;
  std::unique_ptr<FlowBudget> budget_;
  // Per keypoint of the frame `flow_chain_frame_`: frames in a row it has been a flow-only
  // observation (0 = an ORB keypoint).
  std::vector<int> flow_chain_;
  EntityId flow_chain_frame_ = 0;
  bool flow_active_ = false;  // on-demand flow: currently running the flow path
  int flow_calm_ = 0;         // healthy frames in a row while active
  int last_orb_matches_ = 0;  // ORB projection matches of the previous frame (either path)
  int last_n_features_ = 0;   // keypoints of the previous frame (the init extractor has 5x)
  // Flow.triangulate seeds: keypoint of seed_kf_ and its tracked position (measured pixels) in
  // the frame seeds_frame_; snapped = the keypoint of that frame the track ended on, or -1.
  struct FlowSeed {
    int kf_index;
    cv::Point2f uv;
    int snapped;
  };
  KeyFrame* seed_kf_ = nullptr;
  std::vector<FlowSeed> seeds_;
  EntityId seeds_frame_ = 0;

  TrackState state_ = TrackState::kNotInitialized;
  EntityId next_frame_id_ = 1;
  std::optional<Frame> last_frame_;
  Rigid3d last_cam_from_ref_;
  std::optional<Rigid3d> velocity_;  // cam_cur_from_cam_last
  KeyFrame* reference_kf_ = nullptr;
  EntityId last_kf_frame_id_ = 0;
  EntityId last_reloc_frame_id_ = 0;
  EntityId init_frame_id_ = 0;  // frame at which the current map was initialised
  int64_t lost_timestamp_ns_ = 0;
  int last_inliers_ = 0;
  std::optional<Eigen::Vector3d> last_known_center_;  // relocalisation searches near it
  // Flow.recover: the last tracked frame (its image is the flow matcher's anchor).
  struct Anchor {
    EntityId frame_id;
    int64_t timestamp_ns;
    Rigid3d cam_from_world;
    Eigen::Vector3d step;  // velocity's translation per frame (cam_cur_from_cam_last)
    KeyFrame* reference_kf;
    const Map* map;
  };
  std::optional<Anchor> anchor_;

  std::vector<KeyFrame*> local_keyframes_;
  std::vector<MapPoint*> local_points_;

  // Initialisation state.
  std::optional<Frame> init_ref_;
  size_t init_ref_record_ = 0;
  std::vector<cv::Point2f> init_prev_matched_;
  std::vector<cv::Point2f>
      init_flow_pos_;  // current (measured) position of each reference keypoint
  std::vector<bool> init_flow_alive_;

  std::vector<FrameRecord> records_;
};

}  // namespace abslam
