#include "slam/mapping/local_mapper.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "slam/match/orb_matcher.h"
#include "slam/solve/triangulation.h"
#include "slam/util/error.h"

namespace abslam {

namespace {

// x1^T F12 x2 = 0 for undistorted pixels of kf1 and kf2.
Eigen::Matrix3d FundamentalBetween(const KeyFrame* kf1, const KeyFrame* kf2) {
  const Rigid3d c1_from_c2 = kf1->cam_from_world() * kf2->world_from_cam();
  const Eigen::Matrix3d r12 = c1_from_c2.RotationMatrix();
  const Eigen::Vector3d t12 = c1_from_c2.translation;
  const Eigen::Matrix3d k1_inv = kf1->camera.K().inverse();
  const Eigen::Matrix3d k2_inv = kf2->camera.K().inverse();
  return k1_inv.transpose() * Skew(t12) * r12 * k2_inv;
}

bool Aborted(const std::atomic<bool>* abort) { return abort && abort->load(); }

}  // namespace

void MappingOptions::Check() const {
  Require(triangulation_neighbours >= 1, "Mapping.triangulationNeighbours: expected >= 1");
  Require(triangulation_ratio > 0 && triangulation_ratio <= 1,
          "Mapping.triangulationRatio: expected a value in (0, 1]");
  Require(fuse_neighbours >= 1, "Mapping.fuseNeighbours: expected >= 1");
  Require(ba_iterations >= 1, "Mapping.baIterations: expected >= 1");
  Require(ba_function_tolerance >= 0 && ba_function_tolerance < 1,
          "Mapping.baFunctionTolerance: expected a value in [0, 1)");
  Require(redundancy > 0 && redundancy <= 1, "Mapping.redundancy: expected a value in (0, 1]");
  Require(scene_near_factor >= 0 && scene_near_factor <= 1,
          "Mapping.sceneNearFactor: expected a value in [0, 1]");
  Require(scene_far_factor >= 1, "Mapping.sceneFarFactor: expected >= 1");
  Require(parallax_distance_margin >= 1, "Mapping.parallaxDistanceMargin: expected >= 1");
  Require(neighbour_depth_radius >= 0, "Mapping.neighbourDepthRadius: expected >= 0");
  Require(neighbour_depth_min >= 1, "Mapping.neighbourDepthMin: expected >= 1");
  Require(neighbour_depth_factor >= 1, "Mapping.neighbourDepthFactor: expected >= 1");
}

LocalMapper::LocalMapper(const MappingOptions& options) : options_(options) { options_.Check(); }

MappingStats LocalMapper::ProcessKeyFrame(KeyFrame* kf, const std::atomic<bool>* abort) {
  MappingStats stats;
  Map* map = kf->map();
  std::unique_lock<std::mutex> lock(map->mutex());
  if (recent_map_ != map) {
    recent_points_.clear();
    recent_map_ = map;
  }
  if (kf->bad()) return stats;
  ProcessNewKeyFrame(kf);
  MapPointCulling(kf, &stats);
  map->YieldToTracking();
  CreateNewMapPoints(kf, abort, &stats);
  if (!Aborted(abort)) SearchInNeighbors(kf, &stats);  // yields before each fusion target
  map->YieldToTracking();
  if (!Aborted(abort) && map->NumKeyFrames() > 2) LocalBundleAdjustment(kf, &lock, abort, &stats);
  KeyFrameCulling(kf, &stats);
  spdlog::debug(
      "keyframe {} mapped: {} points culled, {} fused, {} BA outliers, {} keyframes culled",
      kf->id(), stats.culled_points, stats.fused, stats.ba_outliers, stats.culled_keyframes);
  return stats;
}

void LocalMapper::ProcessNewKeyFrame(KeyFrame* kf) {
  for (int i = 0; i < kf->N(); ++i) {
    MapPoint* p = kf->MapPointAt(i);
    if (!p) continue;
    if (p->bad()) {
      MapPoint* r = p->Resolve();
      kf->SetMapPoint(i, nullptr);
      if (!r || r->IsInKeyFrame(kf)) continue;
      p = r;
      kf->SetMapPoint(i, p);
    }
    const int existing = p->IndexIn(kf);
    if (existing < 0) {
      p->AddObservation(kf, i);
      p->UpdateNormalAndDepth();
      p->ComputeDistinctiveDescriptor();
    } else if (existing == i) {
      recent_points_.push_back(p);  // points created with this keyframe (initial map)
    } else {
      kf->SetMapPoint(i, nullptr);  // the same point at two keypoints: keep the first
    }
  }
  kf->UpdateConnections();
}

void LocalMapper::MapPointCulling(KeyFrame* kf, MappingStats* stats) {
  const EntityId cur = kf->id();
  constexpr int kThObs = 2;  // mono
  std::vector<MapPoint*> kept;
  kept.reserve(recent_points_.size());
  for (MapPoint* p : recent_points_) {
    if (p->bad()) continue;
    // Found in under a quarter of the frames that should see it, or seen by too few keyframes
    // two keyframes after its creation.
    if (p->FoundRatio() < 0.25 ||
        (cur >= p->first_kf_id() + 2 && p->NumObservations() <= kThObs)) {
      p->SetBadFlag();
      ++stats->culled_points;
    } else if (cur >= p->first_kf_id() + 3) {
      // old enough: leaves the recent list
    } else {
      kept.push_back(p);
    }
  }
  recent_points_.swap(kept);
}

void LocalMapper::CreateNewMapPoints(KeyFrame* kf, const std::atomic<bool>* abort,
                                     MappingStats* stats) {
  std::vector<KeyFrame*> neighbours = kf->GetBestCovisibles(options_.triangulation_neighbours);
  // The keyframe that tracking linked by KLT (AB mode) is triangulated against even when it is
  // not among the best covisibles.
  KeyFrame* linked = kf->flow_links.empty() ? nullptr : kf->flow_link_kf;
  if (linked && std::find(neighbours.begin(), neighbours.end(), linked) == neighbours.end())
    neighbours.push_back(linked);
  const OrbMatcher matcher(options_.triangulation_ratio, false);
  std::vector<std::pair<int, int>> matches;
  const ScalePyramid& pyr = *kf->pyramid;
  const double ratio_factor = 1.5 * pyr.scale_factor;
  const Eigen::Vector3d o1 = kf->CameraCenter();
  const Eigen::Matrix3d k = kf->camera.K();
  const Eigen::Matrix3d k_inv = k.inverse();
  const Eigen::Matrix<double, 3, 4> p1 = k * kf->cam_from_world().ToMatrix3x4();
  const Eigen::Matrix3d rwc1 = kf->world_from_cam().RotationMatrix();
  Map* map = kf->map();
  // Where new points may lie (z in kf): the scene's depth range with margins, and the minimum
  // parallax of the triangulation check below, which bounds the distance along each ray.
  const std::optional<KeyFrame::DepthRange> scene = kf->ComputeSceneDepthRange();
  constexpr double kMaxCosParallax = 0.9998;
  std::vector<std::optional<KeyFrame::DepthRange>> neighbour_depth;
  if (options_.restrict_epipolar_search && options_.neighbour_depth_radius > 0) {
    neighbour_depth =
        kf->NeighbourDepthRanges(options_.neighbour_depth_radius, options_.neighbour_depth_min);
    for (std::optional<KeyFrame::DepthRange>& r : neighbour_depth) {
      if (!r) continue;
      r->min_depth /= options_.neighbour_depth_factor;
      r->max_depth *= options_.neighbour_depth_factor;
    }
  }
  int n_matches = 0;
  const int new_before = stats->new_points;
  for (size_t n = 0; n < neighbours.size(); ++n) {
    if (n > 0) {
      if (Aborted(abort)) return;
      map->YieldToTracking();
    }
    KeyFrame* kf2 = neighbours[n];
    if (kf2->bad()) continue;
    const Eigen::Vector3d o2 = kf2->CameraCenter();
    const double baseline = (o2 - o1).norm();
    const double median2 = kf2->ComputeSceneMedianDepth(2);
    if (median2 <= 0 || baseline / median2 < 0.01) continue;
    TriangulationLimits limits;
    if (options_.restrict_epipolar_search) {
      limits.max_cos_parallax = kMaxCosParallax;
      limits.distance_margin = options_.parallax_distance_margin;
      if (scene) {
        limits.min_depth = scene->min_depth * options_.scene_near_factor;
        limits.max_depth = scene->max_depth * options_.scene_far_factor;
      }
      if (!neighbour_depth.empty()) limits.keypoint_depth = &neighbour_depth;
    }
    matcher.SearchForTriangulation(kf, kf2, FundamentalBetween(kf, kf2), limits, &matches);
    // KLT correspondences after the ORB ones: a keypoint the ORB search matched keeps that match.
    if (kf2 == linked) matches.insert(matches.end(), kf->flow_links.begin(), kf->flow_links.end());
    n_matches += static_cast<int>(matches.size());
    stats->triangulation_matches += static_cast<long>(matches.size());
    const Eigen::Matrix<double, 3, 4> p2 = k * kf2->cam_from_world().ToMatrix3x4();
    const Eigen::Matrix3d rwc2 = kf2->world_from_cam().RotationMatrix();
    for (const auto& [i1, i2] : matches) {
      if (kf->MapPointAt(i1) || kf2->MapPointAt(i2)) continue;
      const cv::KeyPoint& kp1 = kf->keypoints_un[i1];
      const cv::KeyPoint& kp2 = kf2->keypoints_un[i2];
      const Eigen::Vector3d ray1 = rwc1 * (k_inv * Eigen::Vector3d(kp1.pt.x, kp1.pt.y, 1.0));
      const Eigen::Vector3d ray2 = rwc2 * (k_inv * Eigen::Vector3d(kp2.pt.x, kp2.pt.y, 1.0));
      const double cos_parallax = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
      if (!(cos_parallax > 0 && cos_parallax < kMaxCosParallax)) continue;
      const std::optional<Eigen::Vector3d> x =
          TriangulateDlt(p1, p2, {kp1.pt.x, kp1.pt.y}, {kp2.pt.x, kp2.pt.y});
      if (!x || !x->allFinite()) continue;
      const Eigen::Vector3d pc1 = kf->cam_from_world() * *x;
      const Eigen::Vector3d pc2 = kf2->cam_from_world() * *x;
      if (pc1.z() <= 0 || pc2.z() <= 0) continue;
      const Eigen::Vector2d u1 = kf->camera.ProjectUnchecked(pc1);
      const Eigen::Vector2d u2 = kf2->camera.ProjectUnchecked(pc2);
      if ((u1 - Eigen::Vector2d(kp1.pt.x, kp1.pt.y)).squaredNorm() > 5.991 * pyr.sigma2[kp1.octave])
        continue;
      if ((u2 - Eigen::Vector2d(kp2.pt.x, kp2.pt.y)).squaredNorm() > 5.991 * pyr.sigma2[kp2.octave])
        continue;
      const double dist1 = (*x - o1).norm();
      const double dist2 = (*x - o2).norm();
      if (dist1 == 0 || dist2 == 0) continue;
      const double ratio_dist = dist2 / dist1;
      const double ratio_octave = pyr.scale[kp1.octave] / pyr.scale[kp2.octave];
      if (ratio_dist * ratio_factor < ratio_octave || ratio_dist > ratio_octave * ratio_factor)
        continue;
      MapPoint* p = map->CreateMapPoint(*x, kf);
      p->AddObservation(kf, i1);
      p->AddObservation(kf2, i2);
      kf->SetMapPoint(i1, p);
      kf2->SetMapPoint(i2, p);
      p->ComputeDistinctiveDescriptor();
      p->UpdateNormalAndDepth();
      recent_points_.push_back(p);
      ++stats->new_points;
    }
  }
  spdlog::debug("keyframe {}: {} neighbours, {} triangulation matches ({} by flow), {} new points",
                kf->id(), neighbours.size(), n_matches, kf->flow_links.size(),
                stats->new_points - new_before);
}

void LocalMapper::SearchInNeighbors(KeyFrame* kf, MappingStats* stats) {
  std::vector<KeyFrame*> targets;
  for (KeyFrame* n : kf->GetBestCovisibles(options_.fuse_neighbours)) {
    if (n->bad() || n->fuse_target_for_kf == kf->id()) continue;
    targets.push_back(n);
    n->fuse_target_for_kf = kf->id();
  }
  const size_t n_first = targets.size();
  for (size_t t = 0; t < n_first; ++t) {
    for (KeyFrame* n2 : targets[t]->GetBestCovisibles(options_.fuse_second_neighbours)) {
      if (n2->bad() || n2 == kf || n2->fuse_target_for_kf == kf->id()) continue;
      targets.push_back(n2);
      n2->fuse_target_for_kf = kf->id();
    }
  }
  const OrbMatcher matcher;
  for (KeyFrame* t : targets) {
    kf->map()->YieldToTracking();
    std::vector<MapPoint*> points;
    for (MapPoint* p : kf->map_points()) {
      if (p && !p->bad()) points.push_back(p);
    }
    stats->fused += matcher.Fuse(t, points, 3.0);
    stats->fuse_candidates += static_cast<long>(points.size());
  }
  std::vector<MapPoint*> candidates;
  for (KeyFrame* t : targets) {
    for (MapPoint* p : t->map_points()) {
      if (!p || p->bad() || p->fuse_candidate_for_kf == kf->id()) continue;
      p->fuse_candidate_for_kf = kf->id();
      candidates.push_back(p);
    }
  }
  stats->fused += matcher.Fuse(kf, candidates, 3.0);
  stats->fuse_candidates += static_cast<long>(candidates.size());
  for (MapPoint* p : kf->map_points()) {
    if (p && !p->bad()) {
      p->ComputeDistinctiveDescriptor();
      p->UpdateNormalAndDepth();
    }
  }
  kf->UpdateConnections();
}

void LocalMapper::KeyFrameCulling(KeyFrame* kf, MappingStats* stats) {
  constexpr int kThObs = 3;
  Map* map = kf->map();
  int checked = 0;
  for (KeyFrame* kf2 : kf->GetCovisibles()) {
    if (++checked > options_.max_culling_checks) break;
    map->YieldToTracking();
    if (kf2 == map->origin() || kf2->bad()) continue;
    int n_points = 0, n_redundant = 0;
    for (int i = 0; i < kf2->N(); ++i) {
      MapPoint* p = kf2->MapPointAt(i);
      if (!p || p->bad()) continue;
      ++n_points;
      if (p->NumObservations() <= kThObs) continue;
      const int level = kf2->keypoints_un[i].octave;
      int n_obs = 0;
      for (const auto& [okf, idx] : p->observations()) {
        if (okf == kf2) continue;
        if (okf->keypoints_un[idx].octave <= level + 1 && ++n_obs > kThObs) break;
      }
      if (n_obs > kThObs) ++n_redundant;
    }
    if (n_points > 0 && n_redundant > options_.redundancy * n_points) {
      kf2->SetBadFlag();
      ++stats->culled_keyframes;
    }
  }
}

}  // namespace abslam
