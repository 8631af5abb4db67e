// FlowPath's gate (TrackOnDemand, the one place that decides between ORB's step and the flow
// path, by FlowGate's figures) and the image-shift turn of the motion model. The flow path's steps:
// flow_path_track.cc.
#include "slam/tracking/flow_path.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "slam/map/map_point.h"
#include "slam/tracking/frame_pose.h"

namespace abslam {

namespace {

// A map of up to this many keyframes, just initialised from two nearby frames, loses matches
// steadily as the view moves on: a decline, not a bump, which ORB tracks at its own minimum of
// good matches. The gate keeps such maps on ORB's step down to that minimum.
constexpr int kYoungMapKeyFrames = 3;
constexpr int kOrbMinGood = 10;

}  // namespace

FlowPath::FlowPath(const FlowPathOptions& options, const FlowBudgetOptions& budget, uint64_t seed,
                   const PinholeCamera& camera, FlowMatcher* flow)
    : options_(options),
      seed_(seed),
      camera_(camera),
      flow_(flow),
      budget_(budget),
      gate_(options.gate, budget.calm_frames) {}

void FlowPath::Reset() {
  budget_.Reset();
  gate_.Reset();
}

bool FlowPath::TurnByImageShift(const Frame& frame, MotionModel* motion, int n_plain, Frame* turned,
                                int* n_turned) {
  if (!motion->HasMotion()) return false;
  const std::optional<cv::Point2d> shift = flow_->GlobalShift();
  if (!shift) return false;
  // Where the last frame's optical axis lands in this frame: the predicted shift of the far
  // scene, which the correlation of the whole image mostly measures.
  const Rigid3d original = *motion->cur_from_last();
  const Eigen::Vector3d axis = original.rotation * Eigen::Vector3d::UnitZ();
  if (axis.z() < 0.5) return false;
  const double fx = camera_.fx, fy = camera_.fy;
  const Eigen::Vector2d predicted(fx * axis.x() / axis.z(), fy * axis.y() / axis.z());
  const Eigen::Vector2d measured(shift->x, shift->y);
  if ((measured - predicted).norm() <= options_.shift_tolerance_px) return false;
  const Eigen::Vector3d target = Eigen::Vector3d(measured.x() / fx, measured.y() / fy, 1.0);
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(axis, target);
  // Near structure (a road filling the lower image) moves the correlation peak too, so the turn
  // is kept only where ORB's projection search clearly agrees: 20 % and 5 matches more than from
  // the plain model (a tie is noise).
  motion->RefreshLastFrame();
  if (n_plain < 0) {
    Frame plain = frame;
    n_plain = motion->Search(&plain, MotionModel::kSearchTh);
  }
  motion->SetCurFromLast(Rigid3d(turn, Eigen::Vector3d::Zero()) * original);
  Frame searched = frame;
  const int n = motion->Search(&searched, MotionModel::kSearchTh);
  const bool keep = n > n_plain + std::max(5, n_plain / 5);
  spdlog::debug(
      "frame {}: image shift ({:.0f}, {:.0f}) px, motion model ({:.0f}, {:.0f}): {} ({} "
      "ORB matches against {})",
      frame.id, measured.x(), measured.y(), predicted.x(), predicted.y(), keep ? "turned" : "kept",
      n, n_plain);
  if (!keep) {
    motion->SetCurFromLast(original);
    return false;
  }
  if (turned) *turned = std::move(searched);
  if (n_turned) *n_turned = n;
  return true;
}

int FlowPath::NumCandidates(const Frame& last) const {
  int n = 0;
  for (int i = 0; i < last.N(); ++i) {
    const MapPoint* p = last.map_points[i];
    n += (p && !last.outlier[i] && !p->bad()) ? 1 : 0;
  }
  return n;
}

bool FlowPath::TryOrb(Frame* frame, TrackOutput* out, const Context& context, bool* shift_checked) {
  // ORB-SLAM3's motion-model step on a trial copy: if it is short, the frame and the map
  // points are untouched (no outliers discarded) and the flow path starts from scratch.
  MotionModel* motion = context.motion;
  const int n_available = NumCandidates(*motion->last());
  motion->RefreshLastFrame();
  Frame trial = *frame;
  out->n_orb_matches = motion->Search(&trial, MotionModel::kSearchTh);
  // The image-shift check (a phase correlation) runs only where ORB is not calm: a calm frame
  // pays nothing for it, a shaken one may track with the turn.
  if (!gate_.Calm(out->n_orb_matches, trial.N())) {
    *shift_checked = true;
    Frame turned;
    int n_turned = 0;
    if (TurnByImageShift(*frame, motion, out->n_orb_matches, &turned, &n_turned)) {
      trial = std::move(turned);
      out->n_orb_matches = n_turned;
    }
  }
  if (!gate_.Healthy(out->n_orb_matches, trial.N())) return false;
  OptimizeFramePose(&trial);
  int n_good = 0;
  for (int i = 0; i < trial.N(); ++i) {
    const MapPoint* p = trial.map_points[i];
    n_good += (p && !trial.outlier[i] && p->NumObservations() > 0) ? 1 : 0;
  }
  const int min_good =
      context.map_keyframes <= kYoungMapKeyFrames ? kOrbMinGood : options_.gate.min;
  if (n_good < min_good) return false;
  *frame = std::move(trial);
  DiscardOutliersFromView(frame);
  budget_.Update(n_good, std::max(1, n_available));
  return true;
}

bool FlowPath::TrackOnDemand(Frame* frame, TrackOutput* out, const Context& context) {
  if (!options_.gate.on_demand) {
    TurnByImageShift(*frame, context.motion);
    return Track(frame, out, context);
  }
  bool shift_checked = false;
  if (!gate_.active()) {
    if (TryOrb(frame, out, context, &shift_checked)) {
      gate_.OrbTracked(out->n_orb_matches, frame->N());
      return true;
    }
    spdlog::debug("frame {}: ORB tracking short ({} matches after {}), flow path on", frame->id,
                  out->n_orb_matches, gate_.last_orb_matches());
    gate_.SwitchOn();
  } else {
    shift_checked = true;
    TurnByImageShift(*frame, context.motion);
  }
  if (!shift_checked) TurnByImageShift(*frame, context.motion);
  const bool ok = Track(frame, out, context);
  // Off again only when ORB alone is calm, not merely healthy: the hysteresis band keeps a
  // struggling ORB from switching the flow off and on.
  gate_.FlowTracked(out->n_orb_matches, frame->N());
  return ok;
}

bool FlowPath::TrackFromRest(Frame* frame, TrackOutput* out, const Context& context) {
  context.motion->SetCurFromLast(Rigid3d());
  const bool ok = Track(frame, out, context);
  if (ok) gate_.StayOn();
  return ok;
}

}  // namespace abslam
