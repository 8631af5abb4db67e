#include "slam/tracking/lost_frame_recovery.h"

#include <spdlog/spdlog.h>

#include <unordered_set>

#include "slam/map/keyframe.h"
#include "slam/map/map_point.h"
#include "slam/match/flow_matcher.h"
#include "slam/match/orb_matcher.h"
#include "slam/tracking/frame_pose.h"

namespace abslam {

namespace {

constexpr int kAnchorCovisibles = 20;  // keyframes around the anchor's reference
constexpr double kWideTh = 15.0;       // projection window factor, ORB-SLAM3's lost-state value
constexpr double kMidTh = 5.0;
constexpr double kNarrowTh = 3.0;
constexpr int kMinWideMatches = 20;
constexpr int kMinWideInliers = 15;

}  // namespace

LostFrameRecovery::LostFrameRecovery(const RecoveryOptions& options, const PinholeCamera& camera,
                                     FlowMatcher* flow)
    : options_(options), camera_(camera), flow_(flow) {}

void LostFrameRecovery::KeepAnchor(const Frame& frame, const std::optional<Rigid3d>& cur_from_last,
                                   const Map* map) {
  if (!options_.enabled || !frame.cam_from_world) return;
  anchor_ = Anchor{frame.id,
                   frame.timestamp_ns,
                   *frame.cam_from_world,
                   cur_from_last ? cur_from_last->translation
                                 : (anchor_ ? anchor_->step : Eigen::Vector3d::Zero()),
                   frame.reference_kf,
                   map};
  flow_->KeepAnchor();
}

Rigid3d LostFrameRecovery::PredictFromAnchor(const Rigid3d& anchor_cam_from_world,
                                             const Eigen::Vector3d& step, double n_frames,
                                             const std::optional<cv::Point2d>& shift,
                                             const PinholeCamera& camera) {
  // Translation by the anchor's step for every frame since, then the turn that lands the
  // anchor's optical axis on the measured image shift.
  Rigid3d predicted =
      Rigid3d(Eigen::Quaterniond::Identity(), n_frames * step) * anchor_cam_from_world;
  if (shift) {
    const Eigen::Vector3d target(shift->x / camera.fx, shift->y / camera.fy, 1.0);
    predicted = Rigid3d(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), target),
                        Eigen::Vector3d::Zero()) *
                predicted;
  }
  return predicted;
}

std::optional<Rigid3d> LostFrameRecovery::Predict(const Frame& frame, const Map* map,
                                                  std::optional<cv::Point2d>* shift) const {
  if (!options_.enabled || !anchor_) return std::nullopt;
  const Anchor& a = *anchor_;
  if (a.map != map || !a.reference_kf || a.reference_kf->bad() || frame.id <= a.frame_id ||
      frame.timestamp_ns - a.timestamp_ns > static_cast<int64_t>(options_.window_s * 1e9))
    return std::nullopt;
  *shift = flow_->ShiftFromAnchor();
  return PredictFromAnchor(a.cam_from_world, a.step, static_cast<double>(frame.id - a.frame_id),
                           *shift, camera_);
}

bool LostFrameRecovery::Recover(Frame* frame, const Map* map, TrackOutput* out) const {
  std::optional<cv::Point2d> shift;
  const std::optional<Rigid3d> prediction = Predict(*frame, map, &shift);
  if (!prediction) return false;
  const Anchor& a = *anchor_;
  const Rigid3d predicted = *prediction;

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
  if (n_inliers < options_.min_inliers) return false;
  *frame = std::move(trial);
  frame->reference_kf = a.reference_kf;
  out->n_orb_matches = n_wide;
  spdlog::info("recovered frame {} from frame {} ({} inliers)", frame->id, a.frame_id, n_inliers);
  return true;
}

}  // namespace abslam
