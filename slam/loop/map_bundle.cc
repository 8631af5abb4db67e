// A map's bundle adjustment copied out, solved elsewhere, written back (map_bundle.h).
#include "slam/loop/map_bundle.h"

namespace abslam::loop {

// Called with the map mutex held. local: the keyframes to adjust and the points they see, every
// other observer held fixed; nullptr = every keyframe and point (the map's first keyframe
// fixed).
MapBundleJob BuildMapBundleJob(Map* map, const std::set<KeyFrame*, ById>* local) {
  MapBundleJob job;
  BaProblem& problem = job.problem;
  auto add_pose = [&](KeyFrame* k, bool fixed) {
    job.pose_index[k] = static_cast<int>(problem.poses.size());
    problem.poses.push_back({k->cam_from_world(), fixed});
    job.kfs.push_back(k);
  };
  std::vector<MapPoint*> candidates;
  if (local) {
    std::set<MapPoint*, ById> seen;
    for (KeyFrame* k : *local) {
      if (k->bad()) continue;
      add_pose(k, k == map->origin());
      for (MapPoint* p : k->map_points()) {
        if (p && !p->bad() && seen.insert(p).second) candidates.push_back(p);
      }
    }
    std::set<KeyFrame*, ById> observers;
    for (MapPoint* p : candidates) {
      for (const auto& [okf, idx] : p->observations()) {
        if (!okf->bad() && !job.pose_index.count(okf)) observers.insert(okf);
      }
    }
    for (KeyFrame* k : observers) add_pose(k, true);
  } else {
    for (KeyFrame* k : map->KeyFrames()) {
      if (!k->bad()) add_pose(k, k == map->origin());
    }
    candidates = map->MapPoints();
  }
  if (job.kfs.empty()) return job;
  if (!local && (!map->origin() || map->origin()->bad())) problem.poses.front().fixed = true;
  for (MapPoint* p : candidates) {
    if (p->bad() || p->NumObservations() < 2) continue;
    const int pi = static_cast<int>(job.points.size());
    int n = 0;
    for (const auto& [okf, idx] : p->observations()) {
      auto it = job.pose_index.find(okf);
      if (it == job.pose_index.end()) continue;
      const cv::KeyPoint& kp = okf->keypoints_un[idx];
      problem.observations.push_back(
          {it->second, pi, {kp.pt.x, kp.pt.y}, okf->pyramid->inv_sigma2[kp.octave]});
      ++n;
    }
    if (n == 0) continue;
    problem.points.push_back({p->position(), false});
    job.points.push_back(p);
  }
  return job;
}

// Called with the map mutex held.
void WriteBack(const MapBundleJob& job) {
  for (KeyFrame* k : job.kfs) {
    const BaProblem::Pose& pose = job.problem.poses[job.pose_index.at(k)];
    if (!pose.fixed) k->SetPose(pose.cam_from_world);
  }
  for (size_t i = 0; i < job.points.size(); ++i) {
    job.points[i]->SetPosition(job.problem.points[i].p_in_world);
    job.points[i]->UpdateNormalAndDepth();
  }
}

// Called with the map mutex held, after a global BA solved in its own thread: mapping and
// tracking went on meanwhile. Keyframes and points of the problem take the solution (bad ones
// are skipped); keyframes created since follow their spanning-tree parent's correction, and
// points created since follow their reference keyframe's.
void WriteBackFollowing(MapBundleJob* job) {
  std::map<KeyFrame*, Rigid3d, ById> world_old_from_new;  // per corrected keyframe
  for (KeyFrame* k : job->kfs) {
    if (k->bad()) continue;
    const Rigid3d& solved = job->problem.poses[job->pose_index.at(k)].cam_from_world;
    world_old_from_new[k] = k->world_from_cam() * solved;
  }
  for (KeyFrame* k : job->kfs) {
    const BaProblem::Pose& pose = job->problem.poses[job->pose_index.at(k)];
    if (!k->bad() && !pose.fixed) k->SetPose(pose.cam_from_world);
  }
  std::set<MapPoint*, ById> solved_points;
  for (size_t i = 0; i < job->points.size(); ++i) {
    MapPoint* p = job->points[i];
    if (p->bad()) continue;
    solved_points.insert(p);
    p->SetPosition(job->problem.points[i].p_in_world);
    p->UpdateNormalAndDepth();
  }
  Map* map = job->kfs.empty() ? nullptr : job->kfs.front()->map();
  if (!map) return;
  for (KeyFrame* k : map->KeyFrames()) {  // by id: a parent comes before its children
    if (world_old_from_new.count(k)) continue;
    KeyFrame* parent = k->parent();
    if (!parent || !world_old_from_new.count(parent)) continue;
    const Rigid3d correction = world_old_from_new.at(parent);
    world_old_from_new[k] = correction;
    k->SetPose(k->cam_from_world() * correction);
  }
  for (MapPoint* p : map->MapPoints()) {
    if (p->bad() || solved_points.count(p)) continue;
    KeyFrame* ref = p->reference_kf();
    if (!ref || !world_old_from_new.count(ref)) continue;
    p->SetPosition(world_old_from_new.at(ref).Inverse() * p->position());
    p->UpdateNormalAndDepth();
  }
}

}  // namespace abslam::loop
