// The flow path's steps (FlowPath::Track): candidates and their spread selection, KLT seeded
// with the motion-model prediction, snapping, the orientation and PnP outlier checks, ORB's
// projection search from the flow pose, fusion, and pose optimisation.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "slam/map/descriptor.h"
#include "slam/map/map_point.h"
#include "slam/match/orb_matcher.h"
#include "slam/match/rotation_histogram.h"
#include "slam/solve/pnp.h"
#include "slam/tracking/flow_path.h"
#include "slam/tracking/frame_pose.h"

namespace abslam {

namespace {

double ReprojError2(const PinholeCamera& cam, const Rigid3d& pose, const MapPoint* p,
                    const Eigen::Vector2d& uv) {
  const Eigen::Vector3d pc = pose * p->position();
  if (pc.z() <= 0) return 1e18;
  return (cam.ProjectUnchecked(pc) - uv).squaredNorm();
}

constexpr int kMinPnpPairs = 6;       // fewer flow pairs: no PnP pose, no flow matches
constexpr int kMinOrbMatches = 20;    // ORB's motion-model minimum (widened search below it)
constexpr int kMinFusedMatches = 20;  // fewer fused matches: the frame is not optimised
constexpr int kMinGood = 10;          // inliers for the frame to count as tracked

}  // namespace

int FlowPath::ChainOf(const Frame& last, int i) const {
  // Chain length of the last frame's flow-only observations (unknown = as if just started).
  const bool known = chain_frame_ == last.id && chain_.size() == last.flow_only.size();
  return known ? chain_[i] : (last.flow_only[i] ? 1 : 0);
}

FlowPath::Candidates FlowPath::SelectCandidates(const Frame& last, const Context& context) const {
  Candidates c;
  for (int i = 0; i < last.N(); ++i) {
    MapPoint* p = last.map_points[i];
    if (!p || last.outlier[i] || p->bad()) continue;
    if (ChainOf(last, i) >= options_.max_chain && last.flow_only[i]) continue;
    c.index.push_back(i);
    c.point.push_back(p);
    c.uv.push_back(last.keypoints[i].pt);
    c.score.push_back(static_cast<float>(p->NumObservations()) +
                      0.01f * std::min(p->n_found(), 1000));
  }
  if (options_.local_points) AddLocalMapCandidates(last, *context.local_points, &c);
  return c;
}

void FlowPath::AddLocalMapCandidates(const Frame& last, const std::vector<MapPoint*>& local_points,
                                     Candidates* c) const {
  // The last frame's matches are often few exactly when flow is needed. The local-map points
  // that project into the last frame are tracked from their projections too: the last pose is
  // known, so the patch there is the point's. They rank after the last frame's own matches in
  // every cell of the spread selection.
  std::unordered_set<const MapPoint*> taken(c->point.begin(), c->point.end());
  const float margin = static_cast<float>(flow_->options().window) * 0.5f;
  for (MapPoint* p : local_points) {
    if (!p || p->bad() || taken.count(p)) continue;
    const Eigen::Vector3d pc = *last.cam_from_world * p->position();
    if (pc.z() <= 0) continue;
    const Eigen::Vector2d uv = camera_.Distort(camera_.ProjectUnchecked(pc));
    if (uv.x() < margin || uv.y() < margin || uv.x() > camera_.width - 1 - margin ||
        uv.y() > camera_.height - 1 - margin) {
      continue;
    }
    c->index.push_back(-1);
    c->point.push_back(p);
    c->uv.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    c->score.push_back(-1000.0f + static_cast<float>(p->NumObservations()));
  }
}

std::vector<FlowMatch> FlowPath::TrackCandidates(const Candidates& c, const Rigid3d& predicted,
                                                 const Frame& frame,
                                                 std::vector<int>* query_cand) const {
  const std::vector<int> chosen =
      SelectSpreadPoints(c.uv, c.score, cv::Size(camera_.width, camera_.height), budget_.budget());
  std::vector<FlowQuery> queries;
  for (int k : chosen) {
    FlowQuery q{c.uv[k], c.uv[k]};
    const Eigen::Vector3d pc = predicted * c.point[k]->position();
    if (pc.z() > 0) {
      const Eigen::Vector2d uv = camera_.Distort(camera_.ProjectUnchecked(pc));
      if (camera_.InImage(uv))
        q.uv_predicted = cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    queries.push_back(q);
    query_cand->push_back(k);
  }
  return flow_->Track(queries, frame.keypoints);
}

std::vector<FlowPath::Pair> FlowPath::SnapTracks(const std::vector<FlowMatch>& tracks,
                                                 const std::vector<int>& query_cand,
                                                 const Candidates& c, const Frame& frame) const {
  // Snapped or flow-only; one track per current keypoint (the closer snap wins).
  std::vector<Pair> pairs;
  std::unordered_map<int, size_t> by_keypoint;
  for (const FlowMatch& m : tracks) {
    const int k = query_cand[m.query];
    Pair fp{c.index[k], c.point[k], m.keypoint, m.uv_cur, {}};
    // A snap is trusted only when the descriptors agree (TH_HIGH): a nearby corner that is not
    // the tracked one would otherwise pass as a match with a small, biasing error. Such tracks
    // stay flow-only, at the tracked position.
    if (fp.keypoint >= 0 &&
        HammingDistance256(fp.point->descriptor().ptr<uint8_t>(),
                           frame.descriptors.ptr<uint8_t>(fp.keypoint)) > kThHigh) {
      fp.keypoint = -1;
    }
    if (fp.keypoint >= 0) {
      const cv::Point2f& kp = frame.keypoints_un[m.keypoint].pt;
      fp.uv_un = Eigen::Vector2d(kp.x, kp.y);
      auto it = by_keypoint.find(m.keypoint);
      if (it != by_keypoint.end()) {
        const cv::Point2f& kd = frame.keypoints[m.keypoint].pt;
        const double d_new = cv::norm(m.uv_cur - kd), d_old = cv::norm(pairs[it->second].uv - kd);
        if (d_new >= d_old) continue;
        pairs[it->second].keypoint = -2;  // dropped
      }
      by_keypoint[m.keypoint] = pairs.size();
    } else {
      // A projected local-map point must snap: its start is a projection, not a measured
      // corner, and a flow-only observation from it would carry that projection's error into
      // the map.
      if (!options_.flow_only || fp.last_index < 0) continue;
      fp.uv_un = camera_.Undistort({m.uv_cur.x, m.uv_cur.y});
    }
    pairs.push_back(fp);
  }
  pairs.erase(
      std::remove_if(pairs.begin(), pairs.end(), [](const Pair& p) { return p.keypoint == -2; }),
      pairs.end());
  return pairs;
}

void FlowPath::CheckRotation(const Frame& last, const Frame& frame,
                             std::vector<Pair>* pairs) const {
  std::vector<float> diffs;
  std::vector<size_t> ids;
  for (size_t k = 0; k < pairs->size(); ++k) {
    const Pair& p = (*pairs)[k];
    if (p.keypoint < 0 || p.last_index < 0) continue;  // no angle in the last frame
    diffs.push_back(last.keypoints[p.last_index].angle - frame.keypoints[p.keypoint].angle);
    ids.push_back(k);
  }
  const std::vector<bool> keep = RotationConsistency(diffs, kHistoLength, false);
  std::vector<bool> drop(pairs->size(), false);
  for (size_t k = 0; k < ids.size(); ++k) drop[ids[k]] = !keep[k];
  std::vector<Pair> kept;
  for (size_t k = 0; k < pairs->size(); ++k) {
    if (!drop[k]) kept.push_back((*pairs)[k]);
  }
  pairs->swap(kept);
}

std::optional<Rigid3d> FlowPath::RejectByPnp(std::vector<Pair>* pairs) const {
  if (pairs->size() < static_cast<size_t>(kMinPnpPairs)) {
    pairs->clear();
    return std::nullopt;
  }
  std::vector<Eigen::Vector3d> p3;
  std::vector<Eigen::Vector2d> p2;
  for (const Pair& fp : *pairs) {
    p3.push_back(fp.point->position());
    p2.push_back(fp.uv_un);
  }
  PnpRansacOptions pnp;
  pnp.seed = seed_;
  const std::optional<PnpResult> sol = SolvePnpRansac(camera_.K(), p3, p2, pnp);
  if (!sol) {
    pairs->clear();
    return std::nullopt;
  }
  std::vector<Pair> inliers;
  for (int k : sol->inliers) inliers.push_back((*pairs)[k]);
  pairs->swap(inliers);
  return sol->cam_from_world;
}

int FlowPath::SearchOrb(Frame* frame, const Frame& last, bool from_flow_pose) const {
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  const OrbMatcher matcher(0.9, true);
  int n_orb = matcher.SearchByProjection(frame, last, MotionModel::kSearchTh);
  if (n_orb < kMinOrbMatches && !from_flow_pose) {
    std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
    n_orb = matcher.SearchByProjection(frame, last, 2 * MotionModel::kSearchTh);
  }
  return n_orb;
}

int FlowPath::Fuse(Frame* frame, const Frame& last, const std::vector<Pair>& pairs,
                   const Rigid3d& ref_pose) {
  // One keypoint per point, one point per keypoint; disagreement -> lower error wins.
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
  for (const Pair& fp : pairs) {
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
    } else if (fp.last_index >= 0) {
      idx = frame->AddFlowOnlyKeypoint(fp.uv, last.descriptors.row(fp.last_index),
                                       last.keypoints[fp.last_index].octave,
                                       last.keypoints[fp.last_index].angle);
    } else {
      const double dist = (fp.point->position() - ref_pose.Inverse().translation).norm();
      idx = frame->AddFlowOnlyKeypoint(fp.uv, fp.point->descriptor(),
                                       fp.point->PredictLevel(dist, *frame->pyramid), 0.f);
    }
    frame->map_points[idx] = fp.point;
    frame->outlier[idx] = false;
    point_at[fp.point] = idx;
    ++n_flow;
    if (fp.keypoint < 0)
      chain_at[idx] = (fp.last_index >= 0 ? ChainOf(last, fp.last_index) : 0) + 1;
  }
  chain_.assign(frame->flow_only.size(), 0);
  for (const auto& [idx, chain] : chain_at) chain_[idx] = chain;
  chain_frame_ = frame->id;
  return n_flow;
}

bool FlowPath::Track(Frame* frame, TrackOutput* out, const Context& context) {
  MotionModel* motion = context.motion;
  motion->RefreshLastFrame();
  const Frame& last = *motion->last();
  const Rigid3d predicted = motion->Predict();
  frame->cam_from_world = predicted;

  const Candidates candidates = SelectCandidates(last, context);
  const int n_available = static_cast<int>(candidates.index.size());
  std::vector<int> query_cand;
  const std::vector<FlowMatch> tracks = TrackCandidates(candidates, predicted, *frame, &query_cand);
  std::vector<Pair> pairs = SnapTracks(tracks, query_cand, candidates, *frame);
  if (options_.rotation_check) CheckRotation(last, *frame, &pairs);
  const std::optional<Rigid3d> flow_pose = RejectByPnp(&pairs);
  // ORB's projection matches, from the flow pose when there is one.
  const Rigid3d ref_pose = flow_pose.value_or(predicted);
  frame->cam_from_world = ref_pose;
  const int n_orb = SearchOrb(frame, last, flow_pose.has_value());
  const int n_flow = Fuse(frame, last, pairs, ref_pose);
  out->n_orb_matches = n_orb;
  out->n_flow_matches = n_flow;
  int total = 0;
  for (MapPoint* p : frame->map_points) total += p ? 1 : 0;
  bool ok = false;
  int n_good = 0;
  if (total >= kMinFusedMatches) {
    OptimizeFramePose(frame);
    n_good = DiscardOutliersFromView(frame);
    ok = n_good >= kMinGood;
  }
  budget_.Update(n_good, std::max(1, n_available));
  spdlog::debug(
      "frame {}: flow path: {} candidates, {} tracks, {} pairs after PnP{}, {} ORB, "
      "{} fused, {} good",
      frame->id, n_available, tracks.size(), pairs.size(), flow_pose ? "" : " (no PnP pose)", n_orb,
      total, n_good);
  return ok;
}

}  // namespace abslam
