#include "slam/tracking/initializer.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "slam/map/descriptor.h"
#include "slam/map/map.h"
#include "slam/match/flow_matcher.h"
#include "slam/match/orb_matcher.h"
#include "slam/match/rotation_histogram.h"
#include "slam/optimize/bundle_adjuster.h"
#include "slam/solve/two_view.h"

namespace abslam {

namespace {

constexpr int kMinFeatures = 100;  // a frame with at most this many keypoints cannot start
constexpr int kMinMatches = 100;   // ORB-SLAM3's minimum of two-view matches (and live tracks)
constexpr int kMinMapPoints = 50;  // the initial map is refused with fewer triangulated points

}  // namespace

Initializer::Initializer(const InitializerOptions& options, const Shared& shared,
                         const PinholeCamera& camera, FlowMatcher* flow)
    : options_(options), shared_(shared), camera_(camera), flow_(flow) {}

void Initializer::Reset() {
  ref_.reset();
  prev_matched_.clear();
  track_pos_.clear();
  track_alive_.clear();
}

void Initializer::MakeReference(const Frame& frame, size_t record_index) {
  Reset();
  if (frame.N() <= kMinFeatures) return;
  ref_ = frame;
  ref_->cam_from_world = Rigid3d();
  ref_record_ = record_index;
  for (const auto& kp : frame.keypoints_un) prev_matched_.push_back(kp.pt);
  if (flow_ && options_.flow_assist) {
    // Track a spread subset of the reference keypoints (the init extractor gives 5x).
    std::vector<cv::Point2f> uv;
    std::vector<float> score;
    for (const auto& kp : frame.keypoints) {
      uv.push_back(kp.pt);
      score.push_back(kp.response);
    }
    const std::vector<int> chosen =
        SelectSpreadPoints(uv, score, cv::Size(camera_.width, camera_.height), shared_.flow_tracks);
    track_pos_ = uv;
    track_alive_.assign(uv.size(), false);
    for (int i : chosen) track_alive_[i] = true;
  }
}

int Initializer::FlowMatches(Frame* frame, std::vector<int>* matches12) {
  // Follows the selected reference keypoints frame to frame; called on every init frame.
  matches12->assign(ref_->N(), -1);
  if (!flow_ || !flow_->HasPrevious()) {
    std::fill(track_alive_.begin(), track_alive_.end(), false);
    return 0;
  }
  std::vector<FlowQuery> queries;
  std::vector<int> source;
  for (size_t i = 0; i < track_pos_.size(); ++i) {
    if (!track_alive_[i]) continue;
    queries.push_back({track_pos_[i], track_pos_[i]});
    source.push_back(static_cast<int>(i));
  }
  const std::vector<FlowMatch> tracks = flow_->Track(queries, frame->keypoints);
  std::fill(track_alive_.begin(), track_alive_.end(), false);
  std::vector<float> diffs;
  std::vector<int> ids;
  std::vector<int> taken(frame->N(), -1);
  for (const FlowMatch& m : tracks) {
    const int i1 = source[m.query];
    track_alive_[i1] = true;
    track_pos_[i1] = m.uv_cur;
    if (m.keypoint < 0 || taken[m.keypoint] >= 0) continue;
    taken[m.keypoint] = i1;
    (*matches12)[i1] = m.keypoint;
    diffs.push_back(ref_->keypoints[i1].angle - frame->keypoints[m.keypoint].angle);
    ids.push_back(i1);
  }
  if (shared_.rotation_check) {
    const std::vector<bool> keep = RotationConsistency(diffs, kHistoLength, false);
    for (size_t k = 0; k < ids.size(); ++k) {
      if (!keep[k]) (*matches12)[ids[k]] = -1;
    }
  }
  int n = 0;
  for (int m : *matches12) n += m >= 0 ? 1 : 0;
  return n;
}

int Initializer::LiveTracks() const {
  return static_cast<int>(std::count(track_alive_.begin(), track_alive_.end(), true));
}

void Initializer::AttachTrackObservations(Frame* frame, const std::vector<int>& index1,
                                          const std::vector<bool>& triangulated,
                                          std::vector<int>* matches12) {
  // A triangulated track is observed at its snapped keypoint when their descriptors agree, and
  // otherwise (Flow.flowOnly) at the tracked position, carrying the reference's descriptor.
  for (size_t k = 0; k < index1.size(); ++k) {
    const int i1 = index1[k];
    int& i2 = (*matches12)[i1];
    if (!triangulated[k]) {
      i2 = -1;
      continue;
    }
    if (i2 >= 0 &&
        HammingDistance256(ref_->descriptors.row(i1), frame->descriptors.row(i2)) > kThHigh) {
      i2 = -1;
    }
    if (i2 >= 0 || !shared_.flow_only) continue;
    const cv::KeyPoint& ref = ref_->keypoints[i1];
    i2 = frame->AddFlowOnlyKeypoint(track_pos_[i1], ref_->descriptors.row(i1), ref.octave,
                                    ref.angle);
  }
}

Initializer::Result Initializer::Step(Frame* frame, Map* map, size_t record_index,
                                      TrackOutput* out) {
  out->state = FrameOutcome::kInit;
  Result result;
  if (!ref_) {
    MakeReference(*frame, record_index);
    return result;
  }
  if (frame->N() <= kMinFeatures) {
    Reset();
    return result;
  }
  std::vector<int> matches12;
  int n =
      OrbMatcher(0.9, true).SearchForInitialization(*ref_, *frame, &prev_matched_, &matches12, 100);
  out->n_orb_matches = n;
  std::vector<int> flow_matches;
  int live = 0;
  if (flow_ && options_.flow_assist) {
    out->n_flow_matches = FlowMatches(frame, &flow_matches);
    live = LiveTracks();
    if (n < kMinMatches && out->n_flow_matches > n) {
      matches12 = flow_matches;
      n = out->n_flow_matches;
    }
  }
  const bool tracks_usable = options_.flow_geometry && live >= kMinMatches;
  if (n < kMinMatches && !tracks_usable) {
    // ORB-SLAM drops the reference and takes the next frame; this frame serves at once.
    MakeReference(*frame, record_index);
    return result;
  }
  // The matches first, exactly as --mode orb; the live tracks only where they found no geometry.
  Attempt attempt = Attempt::kNoGeometry;
  if (n >= kMinMatches) attempt = TryInitialize(frame, map, &matches12, false, &result, out);
  if (attempt == Attempt::kNoGeometry && tracks_usable) {
    attempt = TryInitialize(frame, map, &flow_matches, true, &result, out);
  }
  if (attempt == Attempt::kTooWeak) result.outcome = Outcome::kRejected;
  if (attempt == Attempt::kInitialised) result.outcome = Outcome::kInitialised;
  return result;
}

Initializer::Attempt Initializer::TryInitialize(Frame* frame, Map* map, std::vector<int>* matches12,
                                                bool from_tracks, Result* result,
                                                TrackOutput* out) {
  std::vector<Eigen::Vector2d> uv1, uv2;
  std::vector<int> index1;
  for (int i1 = 0; i1 < ref_->N(); ++i1) {
    const cv::Point2f& ref = ref_->keypoints_un[i1].pt;
    if (from_tracks) {
      if (!track_alive_[i1]) continue;
      const cv::Point2f& cur = track_pos_[i1];
      uv2.push_back(camera_.Undistort({cur.x, cur.y}));
    } else {
      const int i2 = (*matches12)[i1];
      if (i2 < 0) continue;
      uv2.emplace_back(frame->keypoints_un[i2].pt.x, frame->keypoints_un[i2].pt.y);
    }
    uv1.emplace_back(ref.x, ref.y);
    index1.push_back(i1);
  }
  spdlog::debug("init: frame {} against reference {}: {} {}", frame->id, ref_->id, uv1.size(),
                from_tracks ? "live tracks" : "matches");
  TwoViewOptions tv;
  tv.seed = shared_.seed;
  const std::optional<TwoViewResult> rec = ReconstructTwoView(camera_.K(), uv1, uv2, tv);
  if (!rec) return Attempt::kNoGeometry;
  if (from_tracks) AttachTrackObservations(frame, index1, rec->triangulated, matches12);
  std::vector<Eigen::Vector3d> p_in_cam1(ref_->N());
  std::vector<bool> triangulated(ref_->N(), false);
  for (size_t k = 0; k < index1.size(); ++k) {
    if (!rec->triangulated[k]) continue;
    p_in_cam1[index1[k]] = rec->p_in_cam1[k];
    triangulated[index1[k]] = true;
  }
  return CreateInitialMap(frame, map, *matches12, p_in_cam1, triangulated, rec->cam2_from_cam1,
                          result, out)
             ? Attempt::kInitialised
             : Attempt::kTooWeak;
}

bool Initializer::CreateInitialMap(Frame* frame, Map* map, const std::vector<int>& matches12,
                                   const std::vector<Eigen::Vector3d>& p_in_cam1,
                                   const std::vector<bool>& triangulated,
                                   const Rigid3d& cam2_from_cam1, Result* result,
                                   TrackOutput* out) {
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  frame->cam_from_world = cam2_from_cam1;
  KeyFrame* kf1 = map->CreateKeyFrame(*ref_);
  KeyFrame* kf2 = map->CreateKeyFrame(*frame);
  const ScalePyramid& pyramid = *frame->pyramid;
  BaProblem problem;
  problem.poses.push_back({kf1->cam_from_world(), true});
  problem.poses.push_back({kf2->cam_from_world(), false});
  std::vector<MapPoint*> points;
  for (int i1 = 0; i1 < ref_->N(); ++i1) {
    const int i2 = matches12[i1];
    if (i2 < 0 || !triangulated[i1]) continue;
    MapPoint* p = map->CreateMapPoint(p_in_cam1[i1], kf2);
    kf1->SetMapPoint(i1, p);
    kf2->SetMapPoint(i2, p);
    p->AddObservation(kf1, i1);
    p->AddObservation(kf2, i2);
    p->ComputeDistinctiveDescriptor();
    p->UpdateNormalAndDepth();
    frame->map_points[i2] = p;
    const int pi = static_cast<int>(problem.points.size());
    problem.points.push_back({p->position(), false});
    const auto& k1 = kf1->keypoints_un[i1];
    const auto& k2 = kf2->keypoints_un[i2];
    problem.observations.push_back({0, pi, {k1.pt.x, k1.pt.y}, pyramid.inv_sigma2[k1.octave]});
    problem.observations.push_back({1, pi, {k2.pt.x, k2.pt.y}, pyramid.inv_sigma2[k2.octave]});
    points.push_back(p);
  }
  kf1->UpdateConnections();
  kf2->UpdateConnections();
  BaOptions ba;
  ba.max_iterations = 20;
  SolveBundleAdjustment(camera_, &problem, ba);
  kf2->SetPose(problem.poses[1].cam_from_world);
  for (size_t k = 0; k < points.size(); ++k) points[k]->SetPosition(problem.points[k].p_in_world);

  const double median_depth = kf1->ComputeSceneMedianDepth(2);
  if (median_depth <= 0 || kf2->TrackedMapPoints(1) < kMinMapPoints) {
    spdlog::info("initialisation too weak ({} points, median depth {:.3f}): reset",
                 kf2->TrackedMapPoints(1), median_depth);
    Reset();
    return false;
  }
  const double inv = 1.0 / median_depth;
  Rigid3d pose2 = kf2->cam_from_world();
  pose2.translation *= inv;
  kf2->SetPose(pose2);
  for (MapPoint* p : points) p->SetPosition(p->position() * inv);
  for (MapPoint* p : points) p->UpdateNormalAndDepth();

  frame->cam_from_world = pose2;
  frame->reference_kf = kf2;
  out->n_inliers = static_cast<int>(points.size());
  out->state = FrameOutcome::kOk;
  out->new_keyframes = {kf1, kf2};
  spdlog::info("map {} initialised: {} points, frames {} and {}", map->id(), points.size(),
               ref_->id, frame->id);
  result->first = kf1;
  result->second = kf2;
  result->points = std::move(points);
  result->reference_record = ref_record_;
  result->reference_timestamp_ns = ref_->timestamp_ns;
  Reset();
  return true;
}

}  // namespace abslam
