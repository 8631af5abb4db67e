// Monocular two-view initialisation (ORB-SLAM3's MonocularInitialization) with the flow-assisted
// variant of AB mode: a reference frame, descriptor matches of each later frame against it
// (or, when those fall short, KLT tracks followed frame to frame from the reference), a two-view
// reconstruction, and the initial map of two keyframes after bundle adjustment, scaled to a
// median scene depth of 1. The Tracker owns the map's bookkeeping; this part owns the
// reference and its tracks.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "slam/map/frame.h"
#include "slam/tracking/track_output.h"
#include "slam/tracking/tracking_options.h"

namespace abslam {

class FlowMatcher;
class Map;
class MapPoint;

class Initializer {
 public:
  // What the settings of other parts mean here: Flow.rotationCheck and Flow.flowOnly
  // (FlowPathOptions), the number of reference keypoints followed by KLT (the flow budget's
  // maximum) and the RANSAC seed.
  struct Shared {
    bool rotation_check = true;
    bool flow_only = true;
    int flow_tracks = 2000;
    uint64_t seed = 0;
  };
  // flow: the KLT matcher of AB mode, nullptr in --mode orb.
  Initializer(const InitializerOptions& options, const Shared& shared, const PinholeCamera& camera,
              FlowMatcher* flow);

  enum class Outcome {
    kWaiting,      // no map yet: the frame is the (new) reference or could not start one
    kRejected,     // a map was made and found too weak: the caller discards `map`
    kInitialised,  // the two keyframes and the points are in `map`
  };
  struct Result {
    Outcome outcome = Outcome::kWaiting;
    KeyFrame *first = nullptr, *second = nullptr;  // the reference's and this frame's keyframes
    std::vector<MapPoint*> points;
    size_t reference_record = 0;  // `record_index` of the reference frame's call
    int64_t reference_timestamp_ns = 0;
  };
  // One frame while there is no map. record_index: the index the caller's record of this frame
  // gets (the reference frame's record is rewritten once the map exists). On kInitialised the
  // frame has its pose, reference keyframe and map points, and `out` the new keyframes.
  Result Step(Frame* frame, Map* map, size_t record_index, TrackOutput* out);
  void Reset();

 private:
  enum class Attempt { kNoGeometry, kTooWeak, kInitialised };
  void MakeReference(const Frame& frame, size_t record_index);
  // Two-view reconstruction against the reference from the matches, or (from_tracks) from the
  // live KLT tracks at their positions; on success the initial map.
  Attempt TryInitialize(Frame* frame, Map* map, std::vector<int>* matches12, bool from_tracks,
                        Result* result, TrackOutput* out);
  bool CreateInitialMap(Frame* frame, Map* map, const std::vector<int>& matches12,
                        const std::vector<Eigen::Vector3d>& p_in_cam1,
                        const std::vector<bool>& triangulated, const Rigid3d& cam2_from_cam1,
                        Result* result, TrackOutput* out);
  int FlowMatches(Frame* frame, std::vector<int>* matches12);
  int LiveTracks() const;
  void AttachTrackObservations(Frame* frame, const std::vector<int>& index1,
                               const std::vector<bool>& triangulated, std::vector<int>* matches12);

  InitializerOptions options_;
  Shared shared_;
  PinholeCamera camera_;
  FlowMatcher* flow_;
  std::optional<Frame> ref_;
  size_t ref_record_ = 0;
  std::vector<cv::Point2f> prev_matched_;
  std::vector<cv::Point2f> track_pos_;  // current (measured) position of each reference keypoint
  std::vector<bool> track_alive_;
};

}  // namespace abslam
