// Local bundle adjustment (docs/tracking.md): the current keyframe and its
// covisibles are optimised, the other observers of their points are fixed, and so is the map's
// first keyframe. The problem is copied out, solved with the map mutex released, then written
// back; observations with chi2 > 5.991 or negative depth are erased.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <map>

#include "slam/mapping/local_mapper.h"
#include "slam/optimize/bundle_adjuster.h"

namespace abslam {

bool LocalBaDiverged(const std::vector<KeyFrame*>& local,
                     const std::vector<Rigid3d>& solved_cam_from_world, const KeyFrame* origin,
                     EntityId at_kf) {
  if (local.size() < 3 || solved_cam_from_world.size() != local.size()) return false;
  std::vector<double> spacing;
  for (const KeyFrame* a : local) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const KeyFrame* b : local) {
      if (a != b) nearest = std::min(nearest, (a->CameraCenter() - b->CameraCenter()).norm());
    }
    spacing.push_back(nearest);
  }
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  const double median_spacing = spacing[spacing.size() / 2];
  double max_move = 0.0;
  const KeyFrame* max_kf = nullptr;
  for (size_t i = 0; i < local.size(); ++i) {
    const KeyFrame* k = local[i];
    if (k->bad() || k == origin) continue;
    const double move = (solved_cam_from_world[i].Inverse().translation - k->CameraCenter()).norm();
    if (move > max_move) {
      max_move = move;
      max_kf = k;
    }
  }
  const bool diverged = median_spacing > 0.0 && max_move > kLocalBaMaxMoveSpacings * median_spacing;
  spdlog::log(diverged ? spdlog::level::warn : spdlog::level::debug,
              "local BA at keyframe {}: largest keyframe move {:.4f} (keyframe {}), {:.1f} "
              "spacings{}",
              at_kf, max_move, max_kf ? static_cast<int64_t>(max_kf->id()) : -1,
              median_spacing > 0.0 ? max_move / median_spacing : 0.0,
              diverged ? ": diverged, result discarded" : "");
  return diverged;
}

void LocalMapper::LocalBundleAdjustment(KeyFrame* kf, std::unique_lock<std::mutex>* lock,
                                        const std::atomic<bool>* abort, MappingStats* stats) {
  const EntityId tag = kf->id();
  Map* map = kf->map();
  std::vector<KeyFrame*> local{kf};
  kf->ba_local_for_kf = tag;
  for (KeyFrame* n : kf->GetCovisibles()) {
    if (n->bad() || n->ba_local_for_kf == tag) continue;
    n->ba_local_for_kf = tag;
    local.push_back(n);
  }
  std::vector<MapPoint*> points;
  for (KeyFrame* k : local) {
    for (MapPoint* p : k->map_points()) {
      if (!p || p->bad() || p->ba_local_for_kf == tag) continue;
      p->ba_local_for_kf = tag;
      points.push_back(p);
    }
  }
  std::vector<KeyFrame*> fixed;
  for (MapPoint* p : points) {
    for (const auto& [okf, idx] : p->observations()) {
      if (okf->bad() || okf->ba_local_for_kf == tag || okf->ba_fixed_for_kf == tag) continue;
      okf->ba_fixed_for_kf = tag;
      fixed.push_back(okf);
    }
  }
  const bool origin_local = map->origin() && map->origin()->ba_local_for_kf == tag;
  if (fixed.empty() && !origin_local) return;  // no gauge

  BaProblem problem;
  std::map<KeyFrame*, int, ById> pose_index;
  for (KeyFrame* k : local) {
    pose_index[k] = static_cast<int>(problem.poses.size());
    problem.poses.push_back({k->cam_from_world(), k == map->origin()});
  }
  for (KeyFrame* k : fixed) {
    pose_index[k] = static_cast<int>(problem.poses.size());
    problem.poses.push_back({k->cam_from_world(), true});
  }
  struct ObsRef {
    KeyFrame* kf;
    MapPoint* point;
  };
  std::vector<ObsRef> obs_refs;
  for (size_t pi = 0; pi < points.size(); ++pi) {
    MapPoint* p = points[pi];
    problem.points.push_back({p->position(), false});
    for (const auto& [okf, idx] : p->observations()) {
      auto it = pose_index.find(okf);
      if (it == pose_index.end()) continue;
      const cv::KeyPoint& kp = okf->keypoints_un[idx];
      problem.observations.push_back({it->second,
                                      static_cast<int>(pi),
                                      {kp.pt.x, kp.pt.y},
                                      okf->pyramid->inv_sigma2[kp.octave]});
      obs_refs.push_back({okf, p});
    }
  }
  if (problem.observations.empty()) return;
  const PinholeCamera camera = kf->camera;

  BaOptions options;
  options.max_iterations = options_.ba_iterations;
  options.function_tolerance = options_.ba_function_tolerance;
  options.abort = abort;
  lock->unlock();
  const BaSummary summary = SolveBundleAdjustment(camera, &problem, options);
  lock->lock();
  stats->ba_observation_iterations +=
      static_cast<long>(problem.observations.size()) * std::max(summary.iterations, 1);

  std::vector<Rigid3d> solved;
  for (KeyFrame* k : local) solved.push_back(problem.poses[pose_index[k]].cam_from_world);
  if (LocalBaDiverged(local, solved, map->origin(), kf->id())) {
    ++stats->ba_rejected;
    return;
  }
  for (size_t o = 0; o < obs_refs.size() && o < summary.chi2.size(); ++o) {
    const bool outlier = summary.chi2[o] > 5.991 || !summary.positive_depth[o];
    if (!outlier) continue;
    KeyFrame* okf = obs_refs[o].kf;
    MapPoint* p = obs_refs[o].point;
    if (okf->bad() || p->bad()) continue;
    const int idx = p->IndexIn(okf);
    if (idx < 0) continue;
    okf->EraseMapPointMatch(idx);
    p->EraseObservation(okf);
    ++stats->ba_outliers;
  }
  for (KeyFrame* k : local) {
    if (!k->bad() && k != map->origin()) k->SetPose(problem.poses[pose_index[k]].cam_from_world);
  }
  for (size_t pi = 0; pi < points.size(); ++pi) {
    MapPoint* p = points[pi];
    if (p->bad()) continue;
    p->SetPosition(problem.points[pi].p_in_world);
    p->UpdateNormalAndDepth();
  }
}

}  // namespace abslam
