// Monocular initialisation (reference/orbslam3.md section 2) with the flow-assisted variant of
// issue 5: when descriptor matching against the reference frame falls short, KLT tracks from
// the reference frame give the two-view matches.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "slam/map/descriptor.h"
#include "slam/match/orb_matcher.h"
#include "slam/match/rotation_histogram.h"
#include "slam/optimize/bundle_adjuster.h"
#include "slam/solve/two_view.h"
#include "slam/tracking/tracker.h"

namespace abslam {

void Tracker::ResetInitialization() {
  init_ref_.reset();
  init_prev_matched_.clear();
  init_flow_pos_.clear();
  init_flow_alive_.clear();
}

int Tracker::FlowInitMatches(Frame* frame, std::vector<int>* matches12) {
  // Follows the selected reference keypoints frame to frame; called on every init frame.
  matches12->assign(init_ref_->N(), -1);
  if (!flow_ || !flow_->HasPrevious()) {
    std::fill(init_flow_alive_.begin(), init_flow_alive_.end(), false);
    return 0;
  }
  std::vector<FlowQuery> queries;
  std::vector<int> source;
  for (size_t i = 0; i < init_flow_pos_.size(); ++i) {
    if (!init_flow_alive_[i]) continue;
    queries.push_back({init_flow_pos_[i], init_flow_pos_[i]});
    source.push_back(static_cast<int>(i));
  }
  const std::vector<FlowMatch> tracks = flow_->Track(queries, frame->keypoints);
  std::fill(init_flow_alive_.begin(), init_flow_alive_.end(), false);
  std::vector<float> diffs;
  std::vector<int> ids;
  std::vector<int> taken(frame->N(), -1);
  for (const FlowMatch& m : tracks) {
    const int i1 = source[m.query];
    init_flow_alive_[i1] = true;
    init_flow_pos_[i1] = m.uv_cur;
    if (m.keypoint < 0 || taken[m.keypoint] >= 0) continue;
    taken[m.keypoint] = i1;
    (*matches12)[i1] = m.keypoint;
    diffs.push_back(init_ref_->keypoints[i1].angle - frame->keypoints[m.keypoint].angle);
    ids.push_back(i1);
  }
  if (options_.flow_rotation_check) {
    const std::vector<bool> keep = RotationConsistency(diffs, kHistoLength, false);
    for (size_t k = 0; k < ids.size(); ++k) {
      if (!keep[k]) (*matches12)[ids[k]] = -1;
    }
  }
  int n = 0;
  for (int m : *matches12) n += m >= 0 ? 1 : 0;
  return n;
}

int Tracker::LiveInitTracks() const {
  return static_cast<int>(std::count(init_flow_alive_.begin(), init_flow_alive_.end(), true));
}

void Tracker::AttachTrackObservations(Frame* frame, const std::vector<int>& index1,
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
        HammingDistance256(init_ref_->descriptors.row(i1), frame->descriptors.row(i2)) > kThHigh) {
      i2 = -1;
    }
    if (i2 >= 0 || !options_.flow_only) continue;
    const cv::KeyPoint& ref = init_ref_->keypoints[i1];
    i2 = frame->AddFlowOnlyKeypoint(init_flow_pos_[i1], init_ref_->descriptors.row(i1), ref.octave,
                                    ref.angle);
  }
}

void Tracker::Initialize(Frame* frame, TrackOutput* out) {
  out->state = "init";
  auto make_reference = [&]() {
    ResetInitialization();
    if (frame->N() <= 100) return;
    init_ref_ = *frame;
    init_ref_->cam_from_world = Rigid3d();
    init_ref_record_ = records_.size();
    for (const auto& kp : frame->keypoints_un) init_prev_matched_.push_back(kp.pt);
    if (flow_ && options_.flow_init) {
      // Track a spread subset of the reference keypoints (the init extractor gives 5x).
      std::vector<cv::Point2f> uv;
      std::vector<float> score;
      for (const auto& kp : frame->keypoints) {
        uv.push_back(kp.pt);
        score.push_back(kp.response);
      }
      const std::vector<int> chosen = SelectSpreadPoints(
          uv, score, cv::Size(camera_.width, camera_.height), options_.flow_budget.max_budget);
      init_flow_pos_ = uv;
      init_flow_alive_.assign(uv.size(), false);
      for (int i : chosen) init_flow_alive_[i] = true;
    }
  };
  if (!init_ref_) {
    make_reference();
    Record(*frame, false);
    return;
  }
  if (frame->N() <= 100) {
    ResetInitialization();
    Record(*frame, false);
    return;
  }
  std::vector<int> matches12;
  int n = OrbMatcher(0.9, true).SearchForInitialization(*init_ref_, *frame, &init_prev_matched_,
                                                        &matches12, 100);
  out->n_orb_matches = n;
  std::vector<int> flow_matches;
  int live = 0;
  if (flow_ && options_.flow_init) {
    out->n_flow_matches = FlowInitMatches(frame, &flow_matches);
    live = LiveInitTracks();
    if (n < 100 && out->n_flow_matches > n) {
      matches12 = flow_matches;
      n = out->n_flow_matches;
    }
  }
  const bool tracks_usable = options_.flow_init_geometry && live >= 100;
  if (n < 100 && !tracks_usable) {
    // ORB-SLAM drops the reference and takes the next frame; this frame serves at once.
    make_reference();
    Record(*frame, false);
    return;
  }
  // The matches first, exactly as --mode orb; the live tracks only where they found no geometry.
  InitAttempt attempt = InitAttempt::kNoGeometry;
  if (n >= 100) attempt = TryInitialize(frame, &matches12, false, out);
  if (attempt == InitAttempt::kNoGeometry && tracks_usable) {
    attempt = TryInitialize(frame, &flow_matches, true, out);
  }
  if (attempt != InitAttempt::kInitialised) Record(*frame, false);
}

Tracker::InitAttempt Tracker::TryInitialize(Frame* frame, std::vector<int>* matches12,
                                            bool from_tracks, TrackOutput* out) {
  std::vector<Eigen::Vector2d> uv1, uv2;
  std::vector<int> index1;
  for (int i1 = 0; i1 < init_ref_->N(); ++i1) {
    const cv::Point2f& ref = init_ref_->keypoints_un[i1].pt;
    if (from_tracks) {
      if (!init_flow_alive_[i1]) continue;
      const cv::Point2f& cur = init_flow_pos_[i1];
      uv2.push_back(camera_.Undistort({cur.x, cur.y}));
    } else {
      const int i2 = (*matches12)[i1];
      if (i2 < 0) continue;
      uv2.emplace_back(frame->keypoints_un[i2].pt.x, frame->keypoints_un[i2].pt.y);
    }
    uv1.emplace_back(ref.x, ref.y);
    index1.push_back(i1);
  }
  spdlog::debug("init: frame {} against reference {}: {} {}", frame->id, init_ref_->id, uv1.size(),
                from_tracks ? "live tracks" : "matches");
  TwoViewOptions tv;
  tv.seed = options_.seed;
  const std::optional<TwoViewResult> rec = ReconstructTwoView(camera_.K(), uv1, uv2, tv);
  if (!rec) return InitAttempt::kNoGeometry;
  if (from_tracks) AttachTrackObservations(frame, index1, rec->triangulated, matches12);
  std::vector<Eigen::Vector3d> p_in_cam1(init_ref_->N());
  std::vector<bool> triangulated(init_ref_->N(), false);
  for (size_t k = 0; k < index1.size(); ++k) {
    if (!rec->triangulated[k]) continue;
    p_in_cam1[index1[k]] = rec->p_in_cam1[k];
    triangulated[index1[k]] = true;
  }
  return CreateInitialMap(frame, *matches12, p_in_cam1, triangulated, rec->cam2_from_cam1, out)
             ? InitAttempt::kInitialised
             : InitAttempt::kTooWeak;
}

bool Tracker::CreateInitialMap(Frame* frame, const std::vector<int>& matches12,
                               const std::vector<Eigen::Vector3d>& p_in_cam1,
                               const std::vector<bool>& triangulated, const Rigid3d& cam2_from_cam1,
                               TrackOutput* out) {
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  frame->cam_from_world = cam2_from_cam1;
  KeyFrame* kf1 = map_->CreateKeyFrame(*init_ref_);
  KeyFrame* kf2 = map_->CreateKeyFrame(*frame);
  BaProblem problem;
  problem.poses.push_back({kf1->cam_from_world(), true});
  problem.poses.push_back({kf2->cam_from_world(), false});
  std::vector<MapPoint*> points;
  for (int i1 = 0; i1 < init_ref_->N(); ++i1) {
    const int i2 = matches12[i1];
    if (i2 < 0 || !triangulated[i1]) continue;
    MapPoint* p = map_->CreateMapPoint(p_in_cam1[i1], kf2);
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
    problem.observations.push_back({0, pi, {k1.pt.x, k1.pt.y}, pyramid_->inv_sigma2[k1.octave]});
    problem.observations.push_back({1, pi, {k2.pt.x, k2.pt.y}, pyramid_->inv_sigma2[k2.octave]});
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
  if (median_depth <= 0 || kf2->TrackedMapPoints(1) < 50) {
    spdlog::info("initialisation too weak ({} points, median depth {:.3f}): reset",
                 kf2->TrackedMapPoints(1), median_depth);
    map_->SetDiscarded();
    map_ = atlas_->CreateMap();
    out->map = map_;
    ResetInitialization();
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
  reference_kf_ = kf2;
  local_keyframes_ = {kf2, kf1};
  local_points_ = points;
  last_kf_frame_id_ = frame->id;
  init_frame_id_ = frame->id;
  state_ = TrackState::kOk;
  velocity_.reset();
  last_inliers_ = static_cast<int>(points.size());
  out->n_inliers = last_inliers_;
  out->state = "ok";
  out->new_keyframes = {kf1, kf2};
  records_[init_ref_record_] = {init_ref_->timestamp_ns, map_, kf1, Rigid3d()};
  Record(*frame, true);
  last_cam_from_ref_ = Rigid3d();
  last_frame_ = *frame;
  last_known_center_ = frame->CameraCenter();
  spdlog::info("map {} initialised: {} points, frames {} and {}", map_->id(), points.size(),
               init_ref_->id, frame->id);
  ResetInitialization();
  return true;
}

}  // namespace abslam
