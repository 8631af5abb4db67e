// Flow.recover (AB mode): a lost frame is first searched from a predicted pose, before
// relocalisation. The anchor is the last tracked frame (its image is also the flow matcher's
// anchor); the prediction moves it on by its motion's translation per frame since, and turns
// it by the phase-correlation shift between the anchor's image and this one (a shaken camera's
// rotation is what the constant-velocity model cannot know). The anchor's local map (its
// reference keyframe and best covisibles) is projected with a wide, then narrower windows;
// RecoveryOptions::min_inliers inliers accept. A shaken camera loses single frames to blur;
// relocalising against keyframes fails while the view stays blurred or turned, and the
// prediction bridges the gap.
#pragma once

#include <cstdint>
#include <optional>

#include "slam/map/frame.h"
#include "slam/tracking/track_output.h"
#include "slam/tracking/tracking_options.h"

namespace abslam {

class FlowMatcher;
class KeyFrame;
class Map;

class LostFrameRecovery {
 public:
  // flow: the KLT matcher (never nullptr here).
  LostFrameRecovery(const RecoveryOptions& options, const PinholeCamera& camera, FlowMatcher* flow);

  // A tracked frame becomes the anchor. cur_from_last: the motion into it (none right after a
  // relocalisation: the anchor's step carries over).
  void KeepAnchor(const Frame& frame, const std::optional<Rigid3d>& cur_from_last, const Map* map);
  // Searches a lost frame from the anchor's prediction; on success the frame has its pose,
  // matches and reference keyframe (the anchor's) and out->n_orb_matches the wide matches.
  bool Recover(Frame* frame, const Map* map, TrackOutput* out) const;
  void Reset() { anchor_.reset(); }

 private:
  struct Anchor {
    EntityId frame_id;
    int64_t timestamp_ns;
    Rigid3d cam_from_world;
    Eigen::Vector3d step;  // the motion's translation per frame (cam_cur_from_cam_last)
    KeyFrame* reference_kf;
    const Map* map;
  };
  Rigid3d Predict(const Anchor& a, const Frame& frame, std::optional<cv::Point2d>* shift) const;

  RecoveryOptions options_;
  PinholeCamera camera_;
  FlowMatcher* flow_;
  std::optional<Anchor> anchor_;
};

}  // namespace abslam
