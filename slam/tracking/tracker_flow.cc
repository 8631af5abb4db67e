// The ORB-SLAM3AB flow path (issue 5, paper section II): up to FlowBudget::budget() of the last
// frame's map-point keypoints, spread over the image and preferring well-observed points, are
// tracked by KLT (seeded with the motion-model prediction) into the current frame; tracks snap
// to ORB keypoints (descriptor, octave, angle) or stay flow-only at the tracked position. A
// rotation check and PnP RANSAC reject outliers; the survivors are fused with the ORB projection
// matches (one observation per point and per keypoint, the lower reprojection error wins), then
// pose optimisation runs on the union. Measured pixels for KLT, undistorted for geometry.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "slam/map/descriptor.h"
#include "slam/match/orb_matcher.h"
#include "slam/match/rotation_histogram.h"
#include "slam/solve/pnp.h"
#include "slam/tracking/frame_pose.h"
#include "slam/tracking/tracker.h"

namespace abslam {

namespace {

struct FlowPair {
  int last_index;  // keypoint in the last frame; -1 = a local-map point projected into it
  MapPoint* point;
  int keypoint;           // snapped current keypoint, -1 = flow-only
  cv::Point2f uv;         // tracked (measured) position
  Eigen::Vector2d uv_un;  // undistorted position used for geometry
};

double ReprojError2(const PinholeCamera& cam, const Rigid3d& pose, const MapPoint* p,
                    const Eigen::Vector2d& uv) {
  const Eigen::Vector3d pc = pose * p->position();
  if (pc.z() <= 0) return 1e18;
  return (cam.ProjectUnchecked(pc) - uv).squaredNorm();
}

}  // namespace

bool Tracker::OrbHealthy(int n_orb_matches, int n_features) const {
  if (n_orb_matches < options_.flow_gate_min) return false;
  // A sudden drop against the previous frame is the signature of a bump or of blur; a change of
  // extractor (5x features during initialisation) is not.
  const bool comparable = last_n_features_ > 0 && n_features <= 2 * last_n_features_ &&
                          last_n_features_ <= 2 * n_features;
  return !comparable ||
         n_orb_matches >= options_.flow_gate_ratio * static_cast<double>(last_orb_matches_);
}

bool Tracker::CorrectVelocityByImageShift(const Frame& frame, int n_plain, Frame* turned,
                                          int* n_turned) {
  if (!velocity_) return false;
  const std::optional<cv::Point2d> shift = flow_->GlobalShift();
  if (!shift) return false;
  // Where the last frame's optical axis lands in this frame: the predicted shift of the far
  // scene, which the correlation of the whole image mostly measures.
  const Eigen::Vector3d axis = velocity_->rotation * Eigen::Vector3d::UnitZ();
  if (axis.z() < 0.5) return false;
  const double fx = camera_.fx, fy = camera_.fy;
  const Eigen::Vector2d predicted(fx * axis.x() / axis.z(), fy * axis.y() / axis.z());
  const Eigen::Vector2d measured(shift->x, shift->y);
  if ((measured - predicted).norm() <= options_.flow_shift_tolerance_px) return false;
  const Eigen::Vector3d target = Eigen::Vector3d(measured.x() / fx, measured.y() / fy, 1.0);
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(axis, target);
  // Near structure (a road filling the lower image) moves the correlation peak too, so the turn
  // is kept only where ORB's projection search clearly agrees: 20 % and 5 matches more than from
  // the plain model (on shaken KITTI a right turn typically doubles them; a tie is noise).
  UpdateLastFrame();
  if (n_plain < 0) {
    Frame plain = frame;
    n_plain = MotionModelSearch(&plain, kMotionModelTh);
  }
  const Rigid3d original = *velocity_;
  velocity_ = Rigid3d(turn, Eigen::Vector3d::Zero()) * original;
  Frame searched = frame;
  const int n = MotionModelSearch(&searched, kMotionModelTh);
  const bool keep = n > n_plain + std::max(5, n_plain / 5);
  spdlog::debug(
      "frame {}: image shift ({:.0f}, {:.0f}) px, motion model ({:.0f}, {:.0f}): {} ({} "
      "ORB matches against {})",
      frame.id, measured.x(), measured.y(), predicted.x(), predicted.y(), keep ? "turned" : "kept",
      n, n_plain);
  if (!keep) {
    velocity_ = original;
    return false;
  }
  if (turned) *turned = std::move(searched);
  if (n_turned) *n_turned = n;
  return true;
}

int Tracker::NumFlowCandidates() const {
  int n = 0;
  for (int i = 0; i < last_frame_->N(); ++i) {
    const MapPoint* p = last_frame_->map_points[i];
    n += (p && !last_frame_->outlier[i] && !p->bad()) ? 1 : 0;
  }
  return n;
}

bool Tracker::TrackWithFlowOnDemand(Frame* frame, TrackOutput* out) {
  if (!options_.flow_on_demand) {
    CorrectVelocityByImageShift(*frame);
    return TrackWithFlow(frame, out);
  }
  bool ok = false;
  bool done = false;
  bool shift_checked = false;
  if (!flow_active_) {
    // ORB-SLAM3's motion-model step on a trial copy: if it is short, the frame and the map
    // points are untouched (no outliers discarded) and the flow path starts from scratch.
    const int n_available = NumFlowCandidates();
    UpdateLastFrame();
    Frame trial = *frame;
    out->n_orb_matches = MotionModelSearch(&trial, kMotionModelTh);
    // The image-shift check (a phase correlation, ~1.5-2 ms on one core) only where ORB is not
    // comfortable: a calm frame pays nothing for it, a shaken one may track with the turn.
    if (!(OrbHealthy(out->n_orb_matches, trial.N()) &&
          out->n_orb_matches >= options_.flow_calm_min)) {
      shift_checked = true;
      Frame turned;
      int n_turned = 0;
      if (CorrectVelocityByImageShift(*frame, out->n_orb_matches, &turned, &n_turned)) {
        trial = std::move(turned);
        out->n_orb_matches = n_turned;
      }
    }
    if (OrbHealthy(out->n_orb_matches, trial.N())) {
      OptimizeFramePose(&trial);
      int n_good = 0;
      for (int i = 0; i < trial.N(); ++i) {
        const MapPoint* p = trial.map_points[i];
        n_good += (p && !trial.outlier[i] && p->NumObservations() > 0) ? 1 : 0;
      }
      // A map of up to 3 keyframes, just initialised from two nearby frames, loses matches
      // steadily as the view moves on: a decline, not a bump, which ORB tracks at its own 10
      // inliers. Switching to flow there made AB leave ORB's trajectory on calm roads
      // (smooth-road 8 s: ATE 0.32-0.46 % against ORB's 0.13 %); shaken runs are unchanged.
      constexpr int kYoungMapKeyFrames = 3, kOrbMinGood = 10;
      const int min_good =
          map_->NumKeyFrames() <= kYoungMapKeyFrames ? kOrbMinGood : options_.flow_gate_min;
      if (n_good >= min_good) {
        *frame = std::move(trial);
        DiscardOutliers(frame);
        budget_->Update(n_good, std::max(1, n_available));
        ok = done = true;
      }
    }
    if (!done) {
      spdlog::debug("frame {}: ORB tracking short ({} matches after {}), flow path on", frame->id,
                    out->n_orb_matches, last_orb_matches_);
      flow_active_ = true;
      flow_calm_ = 0;
    }
  } else {
    shift_checked = true;
    CorrectVelocityByImageShift(*frame);
  }
  if (!done) {
    if (!shift_checked) CorrectVelocityByImageShift(*frame);
    ok = TrackWithFlow(frame, out);
    // Off again only when ORB alone is comfortable (the budget's notion), not merely healthy:
    // the hysteresis band keeps a struggling ORB from switching the flow off and on.
    const bool calm =
        OrbHealthy(out->n_orb_matches, frame->N()) && out->n_orb_matches >= options_.flow_calm_min;
    flow_calm_ = calm ? flow_calm_ + 1 : 0;
    if (flow_calm_ >= options_.flow_budget.calm_frames) flow_active_ = false;
  }
  last_orb_matches_ = out->n_orb_matches;
  last_n_features_ = frame->N();
  return ok;
}

void Tracker::AddLocalMapCandidates(const Frame& last, std::vector<int>* cand_index,
                                    std::vector<MapPoint*>* cand_point,
                                    std::vector<cv::Point2f>* cand_uv,
                                    std::vector<float>* cand_score) const {
  // The last frame's matches are often few exactly when flow is needed (a shaken, blurred
  // frame matched 40-60 of its local map's points on shaken KITTI). The local-map points that
  // project into the last frame are tracked from their projections too: the last pose is known,
  // so the patch there is the point's. They rank after the last frame's own matches in every
  // cell of the spread selection.
  std::unordered_set<const MapPoint*> taken(cand_point->begin(), cand_point->end());
  const float margin = static_cast<float>(flow_->options().window) * 0.5f;
  for (MapPoint* p : local_points_) {
    if (!p || p->bad() || taken.count(p)) continue;
    const Eigen::Vector3d pc = *last.cam_from_world * p->position();
    if (pc.z() <= 0) continue;
    const Eigen::Vector2d uv = camera_.Distort(camera_.ProjectUnchecked(pc));
    if (uv.x() < margin || uv.y() < margin || uv.x() > camera_.width - 1 - margin ||
        uv.y() > camera_.height - 1 - margin) {
      continue;
    }
    cand_index->push_back(-1);
    cand_point->push_back(p);
    cand_uv->emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    cand_score->push_back(-1000.0f + static_cast<float>(p->NumObservations()));
  }
}

bool Tracker::TrackWithFlow(Frame* frame, TrackOutput* out) {
  UpdateLastFrame();
  const Frame& last = *last_frame_;
  const Rigid3d predicted = *velocity_ * *last.cam_from_world;
  frame->cam_from_world = predicted;

  // 1-2. Candidates and spread selection.
  std::vector<int> cand_index;  // keypoint of the last frame, -1 = projected local-map point
  std::vector<MapPoint*> cand_point;
  std::vector<cv::Point2f> cand_uv;
  std::vector<float> cand_score;
  // Chain length of the last frame's flow-only observations (unknown = as if just started).
  const bool chain_known =
      flow_chain_frame_ == last.id && flow_chain_.size() == last.flow_only.size();
  auto chain_of = [&](int i) { return chain_known ? flow_chain_[i] : (last.flow_only[i] ? 1 : 0); };
  for (int i = 0; i < last.N(); ++i) {
    MapPoint* p = last.map_points[i];
    if (!p || last.outlier[i] || p->bad()) continue;
    if (chain_of(i) >= options_.flow_max_chain && last.flow_only[i]) continue;
    cand_index.push_back(i);
    cand_point.push_back(p);
    cand_uv.push_back(last.keypoints[i].pt);
    cand_score.push_back(static_cast<float>(p->NumObservations()) +
                         0.01f * std::min(p->n_found(), 1000));
  }
  if (options_.flow_local_points)
    AddLocalMapCandidates(last, &cand_index, &cand_point, &cand_uv, &cand_score);
  const int n_available = static_cast<int>(cand_index.size());
  const std::vector<int> chosen = SelectSpreadPoints(
      cand_uv, cand_score, cv::Size(camera_.width, camera_.height), budget_->budget());
  // 3. KLT seeded with the motion-model prediction.
  std::vector<FlowQuery> queries;
  std::vector<int> query_last;
  for (int c : chosen) {
    FlowQuery q{cand_uv[c], cand_uv[c]};
    const Eigen::Vector3d pc = predicted * cand_point[c]->position();
    if (pc.z() > 0) {
      const Eigen::Vector2d uv = camera_.Distort(camera_.ProjectUnchecked(pc));
      if (camera_.InImage(uv))
        q.uv_predicted = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    queries.push_back(q);
    query_last.push_back(c);
  }
  const std::vector<FlowMatch> tracks = flow_->Track(queries, frame->keypoints);

  // 4. Snapped or flow-only; one track per current keypoint (the closer snap wins).
  std::vector<FlowPair> pairs;
  std::unordered_map<int, size_t> by_keypoint;
  for (const FlowMatch& m : tracks) {
    const int c = query_last[m.query];
    FlowPair fp{cand_index[c], cand_point[c], m.keypoint, m.uv_cur, {}};
    // A snap is trusted only when the descriptors agree (TH_HIGH): a nearby corner that is not
    // the tracked one would otherwise pass as a match with a small, biasing error. Such tracks
    // stay flow-only, at the tracked position.
    if (fp.keypoint >= 0 &&
        HammingDistance256(fp.point->descriptor().ptr<uint8_t>(),
                           frame->descriptors.ptr<uint8_t>(fp.keypoint)) > kThHigh) {
      fp.keypoint = -1;
    }
    if (fp.keypoint >= 0) {
      const cv::Point2f& k = frame->keypoints_un[m.keypoint].pt;
      fp.uv_un = Eigen::Vector2d(k.x, k.y);
      auto it = by_keypoint.find(m.keypoint);
      if (it != by_keypoint.end()) {
        const cv::Point2f& kd = frame->keypoints[m.keypoint].pt;
        const double d_new = cv::norm(m.uv_cur - kd), d_old = cv::norm(pairs[it->second].uv - kd);
        if (d_new >= d_old) continue;
        pairs[it->second].keypoint = -2;  // dropped
      }
      by_keypoint[m.keypoint] = pairs.size();
    } else {
      // A projected local-map point must snap: its start is a projection, not a measured
      // corner, and a flow-only observation from it would carry that projection's error into
      // the map (it tripled ATE on the synthetic snow sequences).
      if (!options_.flow_only || fp.last_index < 0) continue;
      fp.uv_un = camera_.Undistort({m.uv_cur.x, m.uv_cur.y});
    }
    pairs.push_back(fp);
  }
  pairs.erase(std::remove_if(pairs.begin(), pairs.end(),
                             [](const FlowPair& p) { return p.keypoint == -2; }),
              pairs.end());
  // 5a. Rotation consistency on the snapped pairs.
  if (options_.flow_rotation_check) {
    std::vector<float> diffs;
    std::vector<size_t> ids;
    for (size_t k = 0; k < pairs.size(); ++k) {
      if (pairs[k].keypoint < 0 || pairs[k].last_index < 0) continue;  // no angle in the last frame
      diffs.push_back(last.keypoints[pairs[k].last_index].angle -
                      frame->keypoints[pairs[k].keypoint].angle);
      ids.push_back(k);
    }
    const std::vector<bool> keep = RotationConsistency(diffs, kHistoLength, false);
    std::vector<bool> drop(pairs.size(), false);
    for (size_t k = 0; k < ids.size(); ++k) drop[ids[k]] = !keep[k];
    std::vector<FlowPair> kept;
    for (size_t k = 0; k < pairs.size(); ++k) {
      if (!drop[k]) kept.push_back(pairs[k]);
    }
    pairs.swap(kept);
  }
  // 5b. Geometric outlier rejection: PnP RANSAC on the 2D-3D pairs.
  std::optional<Rigid3d> flow_pose;
  if (pairs.size() >= 6) {
    std::vector<Eigen::Vector3d> p3;
    std::vector<Eigen::Vector2d> p2;
    for (const FlowPair& fp : pairs) {
      p3.push_back(fp.point->position());
      p2.push_back(fp.uv_un);
    }
    PnpRansacOptions pnp;
    pnp.seed = options_.seed;
    const std::optional<PnpResult> sol = SolvePnpRansac(camera_.K(), p3, p2, pnp);
    if (sol) {
      flow_pose = sol->cam_from_world;
      std::vector<FlowPair> inl;
      for (int k : sol->inliers) inl.push_back(pairs[k]);
      pairs.swap(inl);
    } else {
      pairs.clear();
    }
  } else {
    pairs.clear();
  }
  // 6. ORB projection matches, from the flow pose when there is one.
  const Rigid3d ref_pose = flow_pose.value_or(predicted);
  frame->cam_from_world = ref_pose;
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  const OrbMatcher matcher(0.9, true);
  int n_orb = matcher.SearchByProjection(frame, last, 15.0);
  if (n_orb < 20 && !flow_pose) {
    std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
    n_orb = matcher.SearchByProjection(frame, last, 30.0);
  }
  // Fusion: one keypoint per point, one point per keypoint; disagreement -> lower error wins.
  std::unordered_map<const MapPoint*, int> point_at;
  for (int i = 0; i < frame->N(); ++i) {
    if (frame->map_points[i]) point_at[frame->map_points[i]] = i;
  }
  auto error_at = [&](const MapPoint* p, int idx) {
    const cv::Point2f& k = frame->keypoints_un[idx].pt;
    return ReprojError2(camera_, ref_pose, p, {k.x, k.y});
  };
  int n_flow = 0;
  std::unordered_map<int, int> chain_at;  // flow-only keypoint of this frame -> chain length
  for (const FlowPair& fp : pairs) {
    auto it = point_at.find(fp.point);
    if (it != point_at.end() && it->second == fp.keypoint) {
      ++n_flow;  // both paths agree
      continue;
    }
    const double e_flow = ReprojError2(camera_, ref_pose, fp.point, fp.uv_un);
    if (it != point_at.end()) {
      if (error_at(fp.point, it->second) <= e_flow) continue;  // the ORB match is better
      frame->map_points[it->second] = nullptr;
      point_at.erase(it);
    }
    int idx = fp.keypoint;
    if (idx >= 0) {
      MapPoint* other = frame->map_points[idx];
      if (other) {
        if (error_at(other, idx) <= e_flow) continue;
        point_at.erase(other);
      }
    } else {
      if (fp.last_index >= 0) {
        idx = frame->AddFlowOnlyKeypoint(fp.uv, last.descriptors.row(fp.last_index),
                                         last.keypoints[fp.last_index].octave,
                                         last.keypoints[fp.last_index].angle);
      } else {
        const double dist = (fp.point->position() - ref_pose.Inverse().translation).norm();
        idx = frame->AddFlowOnlyKeypoint(fp.uv, fp.point->descriptor(),
                                         fp.point->PredictLevel(dist, *frame->pyramid), 0.f);
      }
    }
    frame->map_points[idx] = fp.point;
    frame->outlier[idx] = false;
    point_at[fp.point] = idx;
    ++n_flow;
    if (fp.keypoint < 0) chain_at[idx] = (fp.last_index >= 0 ? chain_of(fp.last_index) : 0) + 1;
  }
  flow_chain_.assign(frame->flow_only.size(), 0);
  for (const auto& [idx, chain] : chain_at) flow_chain_[idx] = chain;
  flow_chain_frame_ = frame->id;
  out->n_orb_matches = n_orb;
  out->n_flow_matches = n_flow;
  int total = 0;
  for (MapPoint* p : frame->map_points) total += p ? 1 : 0;
  bool ok = false;
  int n_good = 0;
  if (total >= 20) {
    OptimizeFramePose(frame);
    n_good = DiscardOutliers(frame);
    ok = n_good >= 10;
  }
  budget_->Update(n_good, std::max(1, n_available));
  spdlog::debug(
      "frame {}: flow path: {} candidates, {} tracks, {} pairs after PnP{}, {} ORB, "
      "{} fused, {} good",
      frame->id, n_available, tracks.size(), pairs.size(), flow_pose ? "" : " (no PnP pose)", n_orb,
      total, n_good);
  return ok;
}

void Tracker::AdvanceSeeds(const Frame& frame) {
  const bool carried = !seeds_.empty() && seed_kf_ && flow_ && flow_->HasPrevious() &&
                       last_frame_ && last_frame_->cam_from_world &&
                       seeds_frame_ == last_frame_->id && seed_kf_->map() == map_;
  if (!carried || seed_kf_->bad()) {
    seeds_.clear();
    return;
  }
  // Seeded with the rotation-only (infinite-depth) homography between the two poses: under
  // shake the rotation carries most of the image motion, and the depths are unknown.
  const Eigen::Matrix3d r_cur_from_last = frame.cam_from_world->RotationMatrix() *
                                          last_frame_->cam_from_world->RotationMatrix().transpose();
  const Eigen::Matrix3d h = camera_.K() * r_cur_from_last * camera_.K().inverse();
  std::vector<FlowQuery> queries;
  queries.reserve(seeds_.size());
  for (const FlowSeed& s : seeds_) {
    FlowQuery q{s.uv, s.uv};
    const Eigen::Vector2d un = camera_.Undistort({s.uv.x, s.uv.y});
    const Eigen::Vector3d x = h * Eigen::Vector3d(un.x(), un.y(), 1.0);
    if (x.z() > 0) {
      const Eigen::Vector2d uv = camera_.Distort(x.head<2>() / x.z());
      if (camera_.InImage(uv))
        q.uv_predicted = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    queries.push_back(q);
  }
  std::vector<FlowSeed> carried_seeds;
  for (const FlowMatch& m : flow_->Track(queries, frame.keypoints)) {
    const bool real = m.keypoint >= 0 && !frame.flow_only[m.keypoint];
    carried_seeds.push_back({seeds_[m.query].kf_index, m.uv_cur, real ? m.keypoint : -1});
  }
  seeds_.swap(carried_seeds);
  seeds_frame_ = frame.id;
}

void Tracker::LinkAndPlantSeeds(const Frame& frame, KeyFrame* kf) {
  if (!flow_ || !options_.flow_triangulate) return;
  // Links: one per keypoint on either side, both still without a map point, descriptors within
  // TH_HIGH (as the flow path's snaps).
  if (!seeds_.empty() && seeds_frame_ == frame.id && seed_kf_ && !seed_kf_->bad() &&
      seed_kf_->map() == kf->map()) {
    std::unordered_set<int> used;
    for (const FlowSeed& s : seeds_) {
      if (s.snapped < 0 || kf->MapPointAt(s.snapped) || seed_kf_->MapPointAt(s.kf_index)) continue;
      if (!used.insert(s.snapped).second) continue;
      if (HammingDistance256(seed_kf_->descriptors.ptr<uint8_t>(s.kf_index),
                             kf->descriptors.ptr<uint8_t>(s.snapped)) > kThHigh) {
        continue;
      }
      kf->flow_links.emplace_back(s.snapped, s.kf_index);
    }
    if (!kf->flow_links.empty()) kf->flow_link_kf = seed_kf_;
  }
  seeds_.clear();
  seed_kf_ = nullptr;
  // New seeds only while the flow path runs: on calm frames the epipolar ORB search fills the
  // map, and AB mode then stays the baseline's code path.
  const bool shaken = !options_.flow_on_demand || flow_active_;
  if (!shaken || options_.flow_seed_budget == 0) return;
  std::vector<cv::Point2f> uv;
  std::vector<float> score;
  std::vector<int> index;
  for (int i = 0; i < kf->N(); ++i) {
    if (frame.flow_only[i] || (frame.map_points[i] && !frame.outlier[i])) continue;
    uv.push_back(frame.keypoints[i].pt);
    score.push_back(frame.keypoints[i].response);
    index.push_back(i);
  }
  const std::vector<int> chosen = SelectSpreadPoints(
      uv, score, cv::Size(camera_.width, camera_.height), options_.flow_seed_budget);
  for (int c : chosen) seeds_.push_back({index[c], uv[c], -1});
  seed_kf_ = kf;
  seeds_frame_ = frame.id;
}

}  // namespace abslam
