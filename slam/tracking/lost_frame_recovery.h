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

  // The anchor's prediction for `frame`, or none when the anchor cannot serve it: none kept, of
  // another map, its reference keyframe gone, not earlier than the frame, or more than
  // Flow.recoverSeconds before it. *shift: the image shift measured from the anchor, if any.
  std::optional<Rigid3d> Predict(const Frame& frame, const Map* map,
                                 std::optional<cv::Point2d>* shift) const;
  // The prediction itself: the anchor's pose moved on by `n_frames` steps of `step` (the
  // motion's translation per frame, cam_cur_from_cam_last), then turned so that the anchor's
  // optical axis lands `shift` pixels from the principal point (the rotation a shaken camera's
  // constant-velocity model cannot know).
  static Rigid3d PredictFromAnchor(const Rigid3d& anchor_cam_from_world,
                                   const Eigen::Vector3d& step, double n_frames,
                                   const std::optional<cv::Point2d>& shift,
                                   const PinholeCamera& camera);

 private:
  struct Anchor {
    EntityId frame_id;
    int64_t timestamp_ns;
    Rigid3d cam_from_world;
    Eigen::Vector3d step;  // the motion's translation per frame (cam_cur_from_cam_last)
    KeyFrame* reference_kf;
    const Map* map;
  };

  RecoveryOptions options_;
  PinholeCamera camera_;
  FlowMatcher* flow_;
  std::optional<Anchor> anchor_;
};

}  // namespace abslam
