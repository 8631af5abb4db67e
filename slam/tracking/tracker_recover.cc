// Flow.recover (AB mode): a lost frame is first searched from a predicted pose, before
// relocalisation. The anchor is the last tracked frame; the prediction moves it on by its
// velocity's translation per frame since, and turns it by the phase-correlation shift between
// the anchor's image and this one (a shaken camera's rotation is what the constant-velocity
// model cannot know). Its local map (the anchor's reference keyframe and best covisibles) is
// projected with a wide, then narrower windows; Flow.recoverInliers inliers accept.
#include <spdlog/spdlog.h>

#include <unordered_set>

#include "slam/match/orb_matcher.h"
#include "slam/tracking/frame_pose.h"
#include "slam/tracking/tracker.h"

namespace abslam {

namespace {

constexpr int kAnchorCovisibles = 20;  // keyframes around the anchor's reference
constexpr double kWideTh = 15.0;       // projection window factor, ORB-SLAM3's lost-state value
constexpr double kMidTh = 5.0;
constexpr double kNarrowTh = 3.0;
constexpr int kMinWideMatches = 20;
constexpr int kMinWideInliers = 15;

}  // namespace

void Tracker::KeepAnchor(const Frame& frame) {
  if (!flow_ || !options_.flow_recover || !frame.cam_from_world) return;
  anchor_ = Anchor{
      frame.id, frame.timestamp_ns, *frame.cam_from_world,
      // Right after a relocalisation there is no velocity: the step carries over.
      velocity_ ? velocity_->translation : (anchor_ ? anchor_->step : Eigen::Vector3d::Zero()),
      frame.reference_kf, map_};
  flow_->KeepAnchor();
}

bool Tracker::RecoverFromAnchor(Frame* frame, TrackOutput* out) {
  if (!flow_ || !options_.flow_recover || !anchor_) return false;
  const Anchor& a = *anchor_;
  if (a.map != map_ || !a.reference_kf || a.reference_kf->bad() || frame->id <= a.frame_id ||
      frame->timestamp_ns - a.timestamp_ns > static_cast<int64_t>(options_.flow_recover_s * 1e9))
    return false;
  // The prediction: translation by the anchor's step for every frame since, then the turn that
  // lands the anchor's optical axis on the measured image shift.
  const double n_steps = static_cast<double>(frame->id - a.frame_id);
  Rigid3d predicted = Rigid3d(Eigen::Quaterniond::Identity(), n_steps * a.step) * a.cam_from_world;
  const std::optional<cv::Point2d> shift = flow_->ShiftFromAnchor();
  if (shift) {
    const Eigen::Vector3d target(shift->x / camera_.fx, shift->y / camera_.fy, 1.0);
    predicted = Rigid3d(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), target),
                        Eigen::Vector3d::Zero()) *
                predicted;
  }

  std::vector<KeyFrame*> keyframes = a.reference_kf->GetBestCovisibles(kAnchorCovisibles);
  keyframes.insert(keyframes.begin(), a.reference_kf);
  std::vector<MapPoint*> points;
  std::unordered_set<const MapPoint*> seen;
  for (const KeyFrame* kf : keyframes) {
    if (kf->bad()) continue;
    for (MapPoint* p : kf->map_points()) {
      if (p && !p->bad() && seen.insert(p).second) points.push_back(p);
    }
  }

  Frame trial = *frame;
  trial.cam_from_world = predicted;
  auto search = [&](double th) {
    std::vector<MapPoint*> unmatched;
    const std::unordered_set<const MapPoint*> matched(trial.map_points.begin(),
                                                      trial.map_points.end());
    for (MapPoint* p : points) {
      if (!matched.count(p) && IsInFrustum(trial, p, 0.5)) unmatched.push_back(p);
    }
    return OrbMatcher(0.8, true).SearchByProjection(&trial, unmatched, th);
  };
  const int n_wide = search(kWideTh);
  int n_wide_inliers = 0, n_inliers = 0;
  if (n_wide >= kMinWideMatches) {
    OptimizeFramePose(&trial);
    n_wide_inliers = DropOutliers(&trial);
  }
  if (n_wide_inliers >= kMinWideInliers) {
    // From the pose the wide matches gave, the whole local map is searched again in a
    // narrower window: the wide one admitted wrong matches, which pulled the pose.
    std::fill(trial.map_points.begin(), trial.map_points.end(), nullptr);
    search(kMidTh);
    OptimizeFramePose(&trial);
    DropOutliers(&trial);
    search(kNarrowTh);
    OptimizeFramePose(&trial);
    n_inliers = DropOutliers(&trial);
  }
  spdlog::debug(
      "frame {}: recovery from frame {} (shift {}): {} wide matches, {} inliers, {} after the "
      "narrow search",
      frame->id, a.frame_id,
      shift ? fmt::format("({:.0f}, {:.0f}) px", shift->x, shift->y) : std::string("none"), n_wide,
      n_wide_inliers, n_inliers);
  if (n_inliers < options_.flow_recover_min_inliers) return false;
  *frame = std::move(trial);
  frame->reference_kf = a.reference_kf;
  reference_kf_ = a.reference_kf;
  out->n_orb_matches = n_wide;
  spdlog::info("recovered frame {} from frame {} ({} inliers)", frame->id, a.frame_id, n_inliers);
  return true;
}

}  // namespace abslam
