// Loop and merge detection, verification, loop correction, map merging and the global BA
// (loop_closer.h). One file of over 500 lines: detection, loop correction and merging share the
// verified Detection, the loop fusion and the map's essential-graph builder, all on the stage's
// private state (place index, consistency chains, loop edges, running keyframe path). The
// solvers (sim3_solver.h, essential_graph.h) and the copied-out bundle adjustment
// (map_bundle.h) are parts of their own, with their own tests.
#include "slam/loop/loop_closer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

#include "slam/loop/essential_graph.h"
#include "slam/loop/map_bundle.h"
#include "slam/loop/path_distance.h"
#include "slam/map/descriptor.h"
#include "slam/optimize/bundle_adjuster.h"
#include "slam/util/error.h"

namespace abslam::loop {

void LoopCloserOptions::Check() const {
  Require(min_map_keyframes >= 2, "Loop.minMapKeyFrames: expected an integer >= 2");
  Require(min_keyframe_age >= 1, "Loop.minAge: expected an integer >= 1");
  Require(candidates >= 1 && candidates <= 20, "Loop.candidates: expected an integer in [1, 20]");
  Require(min_votes >= 1, "Loop.minVotes: expected an integer >= 1");
  Require(min_matches >= 10, "Loop.minMatches: expected an integer >= 10");
  Require(min_sim3_inliers >= 10, "Loop.minInliers: expected an integer >= 10");
  Require(min_projection_matches >= 10, "Loop.minProjectionMatches: expected an integer >= 10");
  Require(projection_radius_px > 0, "Loop.projectionRadius: expected a number > 0");
  Require(required_detections >= 1 && required_detections <= 10,
          "Loop.detections: expected an integer in [1, 10]");
  Require(max_correction > 0 && max_correction <= 1,
          "Loop.maxCorrection: expected a number in (0, 1]");
  Require(consistency_gap >= 1, "Loop.consistencyGap: expected an integer >= 1");
  Require(essential_min_weight >= 15, "Loop.essentialMinWeight: expected an integer >= 15");
  Require(essential_iterations >= 1 && global_ba_iterations >= 1,
          "Loop iterations: expected integers >= 1");
  Require(merge_ba_iterations >= 1 && merge_ba_iterations <= 100,
          "Loop.mergeBAIterations: expected an integer in [1, 100]");
  index.Check();
}

namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Sim3d ToSim3(const Rigid3d& r) { return Sim3d(1.0, r.rotation, r.translation); }
Rigid3d ToRigid(const Sim3d& s) { return Rigid3d(s.rotation, s.translation / s.scale); }

}  // namespace

LoopCloser::LoopCloser(const LoopCloserOptions& options)
    : options_(options),
      index_(options.index),
      consistency_(place::TemporalConsistencyOptions{options.required_detections,
                                                     uint64_t(options.consistency_gap), 1}),
      merge_consistency_(place::TemporalConsistencyOptions{options.required_detections,
                                                           uint64_t(options.consistency_gap), 1}) {
  options_.Check();
}

bool LoopCloser::Verify(KeyFrame* kf, KeyFrame* candidate, Detection* out) const {
  // Window: the candidate and its 10 best covisibles; none may be connected to kf (a window of
  // another map never is; ids are unique within a map only).
  const std::vector<KeyFrame*> window = Window(candidate);
  for (KeyFrame* k : window) {
    if (k == kf || (k->map() == kf->map() && kf->Weight(k) > 0)) return false;
  }
  // Descriptor matches between the map points of kf and of the candidate (ratio 0.9, 50 bits).
  std::vector<Sim3Match> matches;
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> best_for_j(candidate->N(), 257);
  std::vector<int> owner_of_j(candidate->N(), -1);
  // The candidate's keypoints with a map point, their descriptors packed in keypoint order for
  // the brute-force scan.
  std::vector<int> with_point;
  std::vector<uint8_t> packed;
  for (int j = 0; j < candidate->N(); ++j) {
    MapPoint* p2 = candidate->MapPointAt(j);
    if (!p2 || p2->bad()) continue;
    with_point.push_back(j);
    const uint8_t* d2 = candidate->descriptors.ptr<uint8_t>(j);
    packed.insert(packed.end(), d2, d2 + 32);
  }
  const int n_with_point = static_cast<int>(with_point.size());
  for (int i = 0; i < kf->N(); ++i) {
    MapPoint* p1 = kf->MapPointAt(i);
    if (!p1 || p1->bad()) continue;
    const BestTwoDistances nn =
        NearestTwo(kf->descriptors.ptr<uint8_t>(i), packed.data(), n_with_point);
    if (!nn.Passes(50, 0.9)) continue;
    const int best = nn.best, best_j = with_point[nn.index];
    if (best >= best_for_j[best_j]) continue;
    best_for_j[best_j] = best;
    owner_of_j[best_j] = i;
  }
  for (int j = 0; j < candidate->N(); ++j) {
    const int i = owner_of_j[j];
    if (i < 0) continue;
    MapPoint* p1 = kf->MapPointAt(i);
    MapPoint* p2 = candidate->MapPointAt(j);
    if (p1 == p2) continue;
    Sim3Match m;
    m.p_in_cam1 = kf->cam_from_world() * p1->position();
    m.p_in_cam2 = candidate->cam_from_world() * p2->position();
    const cv::KeyPoint& k1 = kf->keypoints_un[i];
    const cv::KeyPoint& k2 = candidate->keypoints_un[j];
    m.uv1 = {k1.pt.x, k1.pt.y};
    m.uv2 = {k2.pt.x, k2.pt.y};
    m.sigma2_1 = kf->pyramid->sigma2[k1.octave];
    m.sigma2_2 = candidate->pyramid->sigma2[k2.octave];
    if (m.p_in_cam1.z() <= 0 || m.p_in_cam2.z() <= 0) continue;
    matches.push_back(m);
    pairs.emplace_back(i, j);
  }
  if (static_cast<int>(matches.size()) < options_.min_matches) return false;
  Sim3RansacOptions ro;
  ro.seed = kf->id() * 1000003ull + candidate->id();
  Sim3Estimate e = SolveSim3Ransac(kf->camera, candidate->camera, matches, ro);
  if (!e.ok) return false;
  Sim3d s = e.cam1_from_cam2;
  std::vector<bool> inliers = e.inliers;
  const int n = RefineSim3(kf->camera, candidate->camera, matches, &s, &inliers);
  if (n < options_.min_sim3_inliers) return false;
  // Plausible drift, for loops only (two maps share no path): the correction moves kf by a
  // fraction of the path since the candidate.
  const Sim3d cur_from_world_new = s * ToSim3(candidate->cam_from_world());
  double correction = 0;
  if (candidate->map() == kf->map()) {
    const Eigen::Vector3d centre_new = cur_from_world_new.Inverse() * Eigen::Vector3d::Zero();
    const double jump = (centre_new - kf->CameraCenter()).norm();
    const double path = PathSince(candidate, kf);
    if (jump > options_.max_correction * path) {
      spdlog::debug("loop: keyframe {} on {} rejected: correction {:.3f} over a path of {:.3f}",
                    kf->id(), candidate->id(), jump, path);
      return false;
    }
    correction = path > 0 ? jump / path : 0.0;
  }
  // Projection check: the window's points, moved into kf by the loop Sim(3), are found again.
  const Sim3d& cur_from_world_matched = cur_from_world_new;
  std::set<MapPoint*, ById> seen;
  std::vector<bool> taken(kf->N(), false);
  std::vector<std::pair<int, MapPoint*>> found;
  for (KeyFrame* w : window) {
    for (MapPoint* p : w->map_points()) {
      if (!p || p->bad() || !seen.insert(p).second) continue;
      const Eigen::Vector3d pc = cur_from_world_matched * p->position();
      if (pc.z() <= 0) continue;
      const Eigen::Vector2d uv = kf->camera.ProjectUnchecked(pc);
      if (!kf->IsInImage(uv.x(), uv.y())) continue;
      int best = 51, best_i = -1;
      for (int i : kf->GetFeaturesInArea(uv.x(), uv.y(), options_.projection_radius_px)) {
        if (taken[i]) continue;
        const int d = HammingDistance256(p->descriptor(), kf->descriptors.row(i));
        if (d < best) {
          best = d;
          best_i = i;
        }
      }
      if (best_i < 0) continue;
      taken[best_i] = true;
      found.emplace_back(best_i, p);
    }
  }
  if (static_cast<int>(found.size()) < options_.min_projection_matches) return false;
  out->matched = candidate;
  out->cur_from_matched = s;
  out->inliers = n;
  out->correction = correction;
  out->fused = std::move(found);
  return true;
}

double LoopCloser::PathSince(const KeyFrame* older, const KeyFrame* kf) const {
  const auto from = path_at_.find(older), to = path_at_.find(kf);
  if (from == path_at_.end() || to == path_at_.end()) return 0.0;
  std::vector<std::pair<double, double>> links;
  for (const auto& [a, b] : loop_edges_) {
    const auto pa = path_at_.find(a), pb = path_at_.find(b);
    if (pa != path_at_.end() && pb != path_at_.end()) links.emplace_back(pa->second, pb->second);
  }
  return PathDistance(from->second, to->second, links);
}

std::vector<KeyFrame*> LoopCloser::PlaceCandidates(const cv::Mat& descriptors, const Map& map,
                                                   int max_results) {
  std::vector<KeyFrame*> out;
  if (!options_.enable) return out;
  std::lock_guard<std::mutex> lock(index_mutex_);
  auto accept = [&](const place::PlaceId& p) {
    const PlaceEntry& e = places_.at(p);
    return e.map == map.id() && !e.kf->bad();
  };
  for (const place::PlaceCandidate& c :
       index_.Query(descriptors, max_results, options_.min_votes, accept)) {
    out.push_back(places_.at(c.id).kf);
  }
  return out;
}

LoopCloser::Detection LoopCloser::BestVerified(
    KeyFrame* kf, const std::function<bool(const place::PlaceId&)>& accept,
    std::unique_lock<std::mutex>* map_lock, std::vector<double>* query_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<KeyFrame*> candidates;
  {
    // The query reads kf's descriptors, this stage's place table, and through `accept` bad flags
    // and covisibility weights: structure that only the mapping thread, this one, writes. It
    // runs with the map mutex released, as a BA solve does, so that tracking need not wait the
    // few milliseconds it takes; tracking only reads structure meanwhile.
    map_lock->unlock();
    std::lock_guard<std::mutex> index_lock(index_mutex_);
    for (const place::PlaceCandidate& c :
         index_.Query(kf->descriptors, options_.candidates, options_.min_votes, accept)) {
      candidates.push_back(places_.at(c.id).kf);
    }
  }
  map_lock->lock();
  query_ms->push_back(MsSince(t0));
  Detection best;
  for (KeyFrame* c : candidates) {
    kf->map()->YieldToTracking();
    Detection d;
    if (Verify(kf, c, &d) && d.inliers > best.inliers) best = std::move(d);
  }
  return best;
}

bool LoopCloser::ProcessKeyFrame(KeyFrame* kf, const std::atomic<bool>* abort) {
  if (!options_.enable || !kf) return false;
  Map* map = kf->map();
  std::unique_lock<std::mutex> lock(map->mutex());
  if (kf->bad() || map->discarded()) return false;
  const place::PlaceId id{map->id(), kf->id()};
  // The running keyframe path: the step from the previous keyframe when it is of the same map
  // (a new map after a loss starts from where the last one stopped counting).
  if (map == path_map_) path_travelled_ += (kf->CameraCenter() - path_centre_).norm();
  path_map_ = map;
  path_centre_ = kf->CameraCenter();
  path_at_[kf] = path_travelled_;
  bool closed = false;
  if (map->NumKeyFrames() >= options_.min_map_keyframes) {
    auto accept = [&](const place::PlaceId& p) {
      const PlaceEntry& e = places_.at(p);
      return e.map == map->id() && e.kf->id() + uint64_t(options_.min_keyframe_age) <= kf->id() &&
             !e.kf->bad() && kf->Weight(e.kf) == 0;
    };
    Detection best = BestVerified(kf, accept, &lock, &timings_.query_ms);
    std::optional<place::PlaceId> match;
    if (best.matched) match = place::PlaceId{map->id(), best.matched->id()};
    if (consistency_.Add(match)) {
      spdlog::info(
          "loop: keyframe {} closes on keyframe {} ({} inliers, {} points, scale {:.3f}, "
          "correction {:.3f} of the path)",
          kf->id(), best.matched->id(), best.inliers, best.fused.size(),
          best.cur_from_matched.scale, best.correction);
      loops_.push_back({kf->timestamp_ns(), map->id(), kf->id(), best.matched->id(), best.inliers,
                        int(best.fused.size()), best.cur_from_matched.scale});
      CorrectLoop(kf, best, abort);
      closed = true;
    }
  }
  if (!closed && options_.merge && map->NumKeyFrames() >= options_.min_map_keyframes) {
    // Merge detection: places of older maps (an inactive map has no writer but this stage).
    auto accept = [&](const place::PlaceId& p) {
      const PlaceEntry& e = places_.at(p);
      return e.map < map->id() && !e.kf->map()->discarded() && !e.kf->bad();
    };
    const Detection best = BestVerified(kf, accept, &lock, &timings_.merge_query_ms);
    std::optional<place::PlaceId> match;
    if (best.matched) match = place::PlaceId{best.matched->map()->id(), best.matched->id()};
    if (merge_consistency_.Add(match)) {
      MergeMaps(kf, best, abort);
      closed = true;
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> index_lock(index_mutex_);
    index_.Add(id, kf->descriptors);
    places_[id] = {kf, map->id()};
  }
  timings_.insert_ms.push_back(MsSince(t1));
  return closed;
}

// Called with the map mutex held. Loop fusion: kf's keypoints take the matched window's points
// (duplicates merge into them), then the window's points, projected into every keyframe of the
// neighbourhood, replace the duplicates they land on (ORB-SLAM3's SearchAndFuse).
void LoopCloser::FuseDuplicates(KeyFrame* kf, const Detection& d,
                                const std::vector<KeyFrame*>& neighbourhood) const {
  for (const auto& [index, loop_point_in] : d.fused) {
    MapPoint* loop_point = loop_point_in->Resolve();
    if (!loop_point) continue;
    MapPoint* own = kf->MapPointAt(index);
    if (own == loop_point) continue;
    if (own && !own->bad()) {
      own->Replace(loop_point);
    } else if (!loop_point->IsInKeyFrame(kf)) {
      kf->SetMapPoint(index, loop_point);
      loop_point->AddObservation(kf, index);
      loop_point->ComputeDistinctiveDescriptor();
    }
  }
  std::vector<MapPoint*> loop_points;
  {
    std::set<MapPoint*, ById> seen;
    for (KeyFrame* w : Window(d.matched)) {
      for (MapPoint* p : w->map_points()) {
        if (p && !p->bad() && seen.insert(p).second) loop_points.push_back(p);
      }
    }
  }
  for (KeyFrame* k : neighbourhood) {
    if (k->bad() || k == kf) continue;
    for (MapPoint* p_in : loop_points) {
      MapPoint* p = p_in->Resolve();
      if (!p || p->IsInKeyFrame(k)) continue;
      const Eigen::Vector3d pc = k->cam_from_world() * p->position();
      if (pc.z() <= 0) continue;
      const Eigen::Vector2d uv = k->camera.ProjectUnchecked(pc);
      if (!k->IsInImage(uv.x(), uv.y())) continue;
      int best = 51, best_i = -1;
      for (int i : k->GetFeaturesInArea(uv.x(), uv.y(), options_.fuse_radius_px)) {
        const int dist = HammingDistance256(p->descriptor(), k->descriptors.row(i));
        if (dist < best) {
          best = dist;
          best_i = i;
        }
      }
      if (best_i < 0) continue;
      MapPoint* own = k->MapPointAt(best_i);
      if (own == p) continue;
      if (own && !own->bad()) {
        own->Replace(p);
      } else {
        k->SetMapPoint(best_i, p);
        p->AddObservation(k, best_i);
      }
    }
  }
}

std::vector<KeyFrame*> LoopCloser::Window(KeyFrame* kf) {
  std::vector<KeyFrame*> window{kf};
  for (KeyFrame* k : kf->GetBestCovisibles(10)) window.push_back(k);
  return window;
}

// Called with the map mutex held.
void LoopCloser::CorrectLoop(KeyFrame* kf, const Detection& d, const std::atomic<bool>* abort) {
  InterruptGlobalBA();
  Map* map = kf->map();
  const std::vector<KeyFrame*> all = map->KeyFrames();  // by id
  PoseTable before;                                     // uncorrected cam_from_world
  for (KeyFrame* k : all) before[k] = ToSim3(k->cam_from_world());
  // The neighbourhood of kf moves with the loop Sim(3).
  const Sim3d cur_new = d.cur_from_matched * ToSim3(d.matched->cam_from_world());
  std::vector<KeyFrame*> neighbourhood{kf};
  for (KeyFrame* k : kf->GetCovisibles()) neighbourhood.push_back(k);
  PoseTable corrected;
  for (KeyFrame* k : neighbourhood) {
    const Rigid3d k_from_cur = k->cam_from_world() * kf->world_from_cam();
    corrected[k] = ToSim3(k_from_cur) * cur_new;
  }
  // Each point seen by the neighbourhood moves once, with the first keyframe that sees it, and
  // later follows that keyframe through the essential graph (its reference keyframe may lie
  // outside the neighbourhood, uncorrected: ORB-SLAM3's mnCorrectedReference).
  PointAnchors anchors;
  for (auto& [k, s_new] : corrected) {
    const Sim3d world_new_from_old = s_new.Inverse() * before[k];
    for (MapPoint* p : k->map_points()) {
      if (!p || p->bad() || !anchors.emplace(p, k).second) continue;
      p->SetPosition(world_new_from_old * p->position());
    }
  }
  for (auto& [k, s_new] : corrected) k->SetPose(ToRigid(s_new));
  for (const auto& [p, k] : anchors) p->UpdateNormalAndDepth();
  FuseDuplicates(kf, d, neighbourhood);
  // New links across the loop.
  std::map<KeyFrame*, std::set<KeyFrame*, ById>, ById> previous;
  for (KeyFrame* k : neighbourhood) {
    const auto cov = k->GetCovisibles();
    previous[k] = {cov.begin(), cov.end()};
  }
  for (KeyFrame* k : neighbourhood) {
    if (!k->bad()) k->UpdateConnections();
  }
  loop_edges_.emplace_back(kf, d.matched);
  std::vector<std::pair<KeyFrame*, KeyFrame*>> new_links;
  for (KeyFrame* k : neighbourhood) {
    if (k->bad()) continue;
    for (KeyFrame* c : k->GetCovisibles()) {
      if (!previous[k].count(c) && !corrected.count(c)) new_links.emplace_back(k, c);
    }
  }
  PoseTable start = before;
  for (auto& [k, s] : corrected) start[k] = s;
  SolveEssentialGraph(map, before, start, {}, new_links, anchors);
  if (options_.global_ba) GlobalBundleAdjustment(map, kf->camera, abort);
}

// Called with the map mutex held. Vertices: every good keyframe at `start`; fixed: those in
// `fixed`, or the map's first keyframe when `fixed` is empty. Edges: `new_links` and the loop
// edges measured from the start poses, then the spanning tree and strong covisibility
// measured from `measured`. Poses become SE(3) [R | t/s]; every point moves with its anchor in
// `anchors`, else with its reference keyframe.
void LoopCloser::SolveEssentialGraph(Map* map, const PoseTable& measured,
                                     const PoseTable& start_poses,
                                     const std::set<KeyFrame*, ById>& fixed,
                                     const std::vector<std::pair<KeyFrame*, KeyFrame*>>& new_links,
                                     const PointAnchors& anchors) {
  const auto t0 = std::chrono::steady_clock::now();
  EssentialGraph g;
  std::map<KeyFrame*, int, ById> vertex;
  for (KeyFrame* k : map->KeyFrames()) {
    if (k->bad() || !start_poses.count(k) || !measured.count(k)) continue;
    vertex[k] = static_cast<int>(g.vertices.size());
    const bool hold = fixed.empty() ? k == map->origin() : fixed.count(k) > 0;
    g.vertices.push_back({start_poses.at(k), hold});
  }
  if (g.vertices.empty()) return;
  if (fixed.empty() && (!map->origin() || map->origin()->bad())) g.vertices.front().fixed = true;
  std::set<std::pair<int, int>> edges;
  auto add_edge = [&](KeyFrame* a, KeyFrame* b, const Sim3d& a_from_b) {
    if (!vertex.count(a) || !vertex.count(b) || a == b) return;
    const int i = vertex[a], j = vertex[b];
    if (!edges.insert({std::min(i, j), std::max(i, j)}).second) return;
    g.edges.push_back({i, j, a_from_b, 1.0});
  };
  auto from_start = [&](KeyFrame* a, KeyFrame* b) {
    if (!vertex.count(a) || !vertex.count(b)) return;
    add_edge(a, b,
             g.vertices[vertex[a]].cam_from_world * g.vertices[vertex[b]].cam_from_world.Inverse());
  };
  for (const auto& [a, b] : new_links) from_start(a, b);
  for (const auto& [a, b] : loop_edges_) {
    if (!a->bad() && !b->bad()) from_start(a, b);
  }
  for (const auto& [k, v] : vertex) {
    const Sim3d& mk = measured.at(k);
    if (KeyFrame* p = k->parent(); p && measured.count(p))
      add_edge(k, p, mk * measured.at(p).Inverse());
    for (KeyFrame* c : k->GetCovisiblesByWeight(options_.essential_min_weight)) {
      if (c->id() < k->id() && !c->bad() && measured.count(c))
        add_edge(k, c, mk * measured.at(c).Inverse());
    }
  }
  EssentialGraphOptions eo;
  eo.max_iterations = options_.essential_iterations;
  const std::vector<EssentialGraph::Vertex> start = g.vertices;
  const EssentialGraphSummary es = OptimizeEssentialGraph(&g, eo);
  spdlog::info(
      "loop: essential graph of {} keyframes, {} edges: {} iterations, cost {:.4g} -> {:.4g}",
      g.vertices.size(), g.edges.size(), es.iterations, es.initial_cost, es.final_cost);
  for (const auto& [k, v] : vertex) k->SetPose(ToRigid(g.vertices[v].cam_from_world));
  // Points follow their anchor, else their reference keyframe (or the first keyframe observing
  // them).
  for (MapPoint* p : map->MapPoints()) {
    if (p->bad()) continue;
    const auto anchor = anchors.find(p);
    KeyFrame* ref = anchor != anchors.end() ? anchor->second : p->reference_kf();
    if (!ref || ref->bad() || !vertex.count(ref)) {
      ref = nullptr;
      for (const auto& [okf, idx] : p->observations()) {
        if (!okf->bad() && vertex.count(okf)) {
          ref = okf;
          break;
        }
      }
    }
    if (!ref) continue;
    const int v = vertex[ref];
    p->SetPosition(g.vertices[v].cam_from_world.Inverse() *
                   (start[v].cam_from_world * p->position()));
    p->UpdateNormalAndDepth();
  }
  timings_.essential_ms.push_back(MsSince(t0));
}

// Called with the map mutex held. The older map of d.matched is welded into kf's map.
void LoopCloser::MergeMaps(KeyFrame* kf, const Detection& d, const std::atomic<bool>* abort) {
  merge_under_way_ = ++merges_started_;
  InterruptGlobalBA();
  Map* map = kf->map();
  Map* other = d.matched->map();
  const int other_id = other->id();
  // this world <- kf camera <- matched camera <- other world.
  const Sim3d this_from_other = ToSim3(kf->cam_from_world()).Inverse() * d.cur_from_matched *
                                ToSim3(d.matched->cam_from_world());
  spdlog::info(
      "merge: keyframe {} of map {} finds map {} again at its keyframe {} ({} inliers, {} "
      "points, scale {:.3f}): welding map {} into map {}",
      kf->id(), map->id(), other_id, d.matched->id(), d.inliers, d.fused.size(),
      d.cur_from_matched.scale, other_id, map->id());
  {
    // A global BA of the other map may be writing back in its own thread: wait for it (it
    // writes nothing once interrupted, and the other map is left discarded).
    std::lock_guard<std::mutex> other_lock(other->mutex());
    map->Absorb(other, this_from_other);
  }
  {
    std::lock_guard<std::mutex> index_lock(index_mutex_);
    for (auto& [pid, e] : places_) {
      if (e.map == other_id) e.map = map->id();
    }
  }
  merges_.push_back({kf->timestamp_ns(), other_id, map->id(), d.inliers, d.cur_from_matched.scale});
  // Spanning tree: the other map's tree is re-rooted at the matched keyframe, which hangs
  // under kf.
  std::vector<KeyFrame*> path{d.matched};
  while (path.back()->parent() && path.size() < 1000000) path.push_back(path.back()->parent());
  for (size_t i = path.size() - 1; i > 0; --i) path[i]->ChangeParent(path[i - 1]);
  d.matched->ChangeParent(kf);
  // The seam: kf's neighbourhood and the matched window, duplicates fused, connections updated.
  std::vector<KeyFrame*> neighbourhood{kf};
  for (KeyFrame* k : kf->GetCovisibles()) neighbourhood.push_back(k);
  FuseDuplicates(kf, d, neighbourhood);
  std::set<KeyFrame*, ById> seam(neighbourhood.begin(), neighbourhood.end());
  for (KeyFrame* k : Window(d.matched)) seam.insert(k);
  for (KeyFrame* k : seam) {
    if (!k->bad()) k->UpdateConnections();
  }
  for (auto it = seam.begin(); it != seam.end();)
    it = (*it)->bad() ? seam.erase(it) : std::next(it);
  loop_edges_.emplace_back(kf, d.matched);
  // Local BA on the seam, then the essential graph carries the rest of both maps along: edges
  // measured after the weld, before the seam moved; the seam held where its BA put it.
  PoseTable welded;
  for (KeyFrame* k : map->KeyFrames()) welded[k] = ToSim3(k->cam_from_world());
  BundleAdjust(map, kf->camera, &seam, options_.merge_ba_iterations, abort);
  PoseTable after_ba;
  for (KeyFrame* k : map->KeyFrames()) after_ba[k] = ToSim3(k->cam_from_world());
  // The points the seam's BA placed stay with the seam.
  PointAnchors anchors;
  for (KeyFrame* k : seam) {
    for (MapPoint* p : k->map_points()) {
      if (p && !p->bad()) anchors.emplace(p, k);
    }
  }
  SolveEssentialGraph(map, welded, after_ba, seam, {}, anchors);
  if (options_.global_ba) GlobalBundleAdjustment(map, kf->camera, abort);
  spdlog::info("merge: map {} welded into map {}: {} keyframes, {} points", other_id, map->id(),
               map->NumKeyFrames(), map->NumMapPoints());
  merge_under_way_ = 0;
}

void LoopCloser::GlobalBundleAdjustment(Map* map, const PinholeCamera& camera,
                                        const std::atomic<bool>* abort) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!options_.global_ba_thread) {
    if (BundleAdjust(map, camera, nullptr, options_.global_ba_iterations, abort)) {
      timings_.global_ba_ms.push_back(MsSince(t0));
    } else {
      spdlog::info("loop: global BA interrupted, map left as the essential graph placed it");
    }
    return;
  }
  // Threaded runner: the problem is copied here, under the map mutex, and solved by a thread of
  // its own; the previous one, if still running, is told to stop (it then writes nothing).
  InterruptGlobalBA();
  auto job = std::make_shared<MapBundleJob>(BuildMapBundleJob(map, nullptr));
  auto stop = std::make_shared<std::atomic<bool>>(false);
  gba_stop_ = stop;
  gba_threads_.emplace_back([this, map, camera, job, stop, t0] {
    BaOptions options;
    options.max_iterations = options_.global_ba_iterations;
    options.abort = stop.get();
    const bool solved = !SolveBundleAdjustment(camera, &job->problem, options).aborted;
    std::lock_guard<std::mutex> lock(map->mutex());
    if (!solved || stop->load() || map->discarded()) {
      spdlog::info("loop: global BA interrupted, map left as the essential graph placed it");
      return;
    }
    WriteBackFollowing(job.get());
    std::lock_guard<std::mutex> timing_lock(gba_timing_mutex_);
    timings_.global_ba_ms.push_back(MsSince(t0));
  });
}

void LoopCloser::InterruptGlobalBA() {
  if (gba_stop_) gba_stop_->store(true);
}

void LoopCloser::Finish(bool interrupt) {
  if (interrupt) InterruptGlobalBA();
  for (std::thread& t : gba_threads_) {
    if (t.joinable()) t.join();
  }
  gba_threads_.clear();
}

LoopCloser::~LoopCloser() { Finish(/*interrupt=*/true); }

// Called with the map mutex held; the solve runs on a copy, written back only when it finished.
bool LoopCloser::BundleAdjust(Map* map, const PinholeCamera& camera,
                              const std::set<KeyFrame*, ById>* local, int iterations,
                              const std::atomic<bool>* abort) const {
  MapBundleJob job = BuildMapBundleJob(map, local);
  if (job.kfs.empty()) return true;
  BaOptions options;
  options.max_iterations = iterations;
  options.abort = abort;
  const BaSummary summary = SolveBundleAdjustment(camera, &job.problem, options);
  if (summary.aborted) return false;
  spdlog::info(
      "loop: bundle adjustment of {} keyframes, {} points: {} iterations, cost {:.4g} -> {:.4g}",
      job.kfs.size(), job.points.size(), summary.iterations, summary.initial_cost,
      summary.final_cost);
  WriteBack(job);
  return true;
}

}  // namespace abslam::loop
