// The last tracked frame and ORB-SLAM3's constant-velocity model: the frame-to-frame relative
// pose cam_cur_from_cam_last of the last two tracked frames, assumed to repeat. The last frame's
// pose is kept relative to its reference keyframe, so that it follows the keyframe after bundle
// adjustment (RefreshLastFrame). Shared by the Tracker and the flow parts.
#pragma once

#include <optional>

#include "slam/map/frame.h"

namespace abslam {

class MotionModel {
 public:
  // ORB-SLAM3's monocular projection window of the motion-model search (x scale factor).
  static constexpr double kSearchTh = 15.0;

  bool HasLastPose() const { return last_ && last_->cam_from_world.has_value(); }
  bool HasMotion() const { return cur_from_last_.has_value(); }
  const std::optional<Frame>& last() const { return last_; }
  std::optional<Frame>& last() { return last_; }
  const std::optional<Rigid3d>& cur_from_last() const { return cur_from_last_; }
  void SetCurFromLast(const std::optional<Rigid3d>& cur_from_last) {
    cur_from_last_ = cur_from_last;
  }

  // Sets the last frame's pose from its reference keyframe's current pose.
  void RefreshLastFrame();
  // The predicted pose of the next frame: cur_from_last * last pose.
  Rigid3d Predict() const { return *cur_from_last_ * *last_->cam_from_world; }
  // ORB-SLAM3's motion-model projection search: frame pose = Predict(), map points cleared,
  // then projection matches against the last frame within `th` pixels (x scale). Returns the
  // number of matches.
  int Search(Frame* frame, double th) const;

  // Map points of the last frame that mapping replaced (fused) point to their replacements.
  void ResolveReplacedPoints();
  // After a frame: the motion from the last frame to `frame` when both have poses and `tracked`,
  // else none. Call before SetLast.
  void UpdateMotion(const Frame& frame, bool tracked);
  // `frame` becomes the last frame when tracked (its pose kept relative to its reference
  // keyframe); an untracked frame leaves no last frame.
  void SetLast(Frame&& frame, bool tracked);
  // The initialisation frame becomes the last frame, at its reference keyframe, with no motion.
  void StartAt(const Frame& frame);
  void ResetMotion() { cur_from_last_.reset(); }
  void Reset();

 private:
  std::optional<Frame> last_;
  Rigid3d last_cam_from_ref_;
  std::optional<Rigid3d> cur_from_last_;  // cam_cur_from_cam_last
};

}  // namespace abslam
