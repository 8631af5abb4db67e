#include "slam/tracking/motion_model.h"

#include <algorithm>

#include "slam/map/keyframe.h"
#include "slam/map/map_point.h"
#include "slam/match/orb_matcher.h"

namespace abslam {

void MotionModel::RefreshLastFrame() {
  if (!last_ || !last_->reference_kf) return;
  last_->cam_from_world = last_cam_from_ref_ * last_->reference_kf->cam_from_world();
}

int MotionModel::Search(Frame* frame, double th) const {
  frame->cam_from_world = Predict();
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  return OrbMatcher(0.9, true).SearchByProjection(frame, *last_, th);
}

void MotionModel::ResolveReplacedPoints() {
  if (!last_) return;
  for (auto& p : last_->map_points) {
    if (p && p->replaced()) p = p->Resolve();
  }
}

void MotionModel::UpdateMotion(const Frame& frame, bool tracked) {
  if (tracked && HasLastPose()) {
    cur_from_last_ = *frame.cam_from_world * last_->cam_from_world->Inverse();
  } else {
    cur_from_last_.reset();
  }
}

void MotionModel::SetLast(Frame&& frame, bool tracked) {
  if (tracked && frame.reference_kf)
    last_cam_from_ref_ = *frame.cam_from_world * frame.reference_kf->world_from_cam();
  last_ = std::move(frame);
  if (!tracked) last_.reset();
}

void MotionModel::StartAt(const Frame& frame) {
  last_cam_from_ref_ = Rigid3d();
  last_ = frame;
  cur_from_last_.reset();
}

void MotionModel::Reset() {
  last_.reset();
  cur_from_last_.reset();
}

}  // namespace abslam
