// A bundle adjustment of a map copied out of it, so it can be solved in place or in a thread of
// its own without the map mutex (the loop stage's global BA and a merge's seam BA), and written
// back: the keyframes and points of the problem take the solution; with WriteBackFollowing,
// keyframes and points created while it was solved follow the correction of their spanning-tree
// parent or reference keyframe (as ORB-SLAM3's RunGlobalBundleAdjustment).
#pragma once

#include <map>
#include <set>
#include <vector>

#include "slam/map/map.h"
#include "slam/optimize/bundle_adjuster.h"

namespace abslam::loop {

struct MapBundleJob {
  BaProblem problem;
  std::map<KeyFrame*, int, ById> pose_index;  // keyframe -> index into problem.poses
  std::vector<KeyFrame*> kfs;
  std::vector<MapPoint*> points;  // point i of problem.points
};

// Called with the map mutex held. local: the keyframes to adjust and the points they see, every
// other observer held fixed; nullptr = every keyframe and point (the map's first keyframe
// fixed). Points seen fewer than twice are left out.
MapBundleJob BuildMapBundleJob(Map* map, const std::set<KeyFrame*, ById>* local);

// Called with the map mutex held: the job's free keyframes and its points take the solution.
void WriteBack(const MapBundleJob& job);

// Called with the map mutex held, after a solve that ran while mapping and tracking went on:
// keyframes and points of the job take the solution (bad ones are skipped); keyframes created
// since follow their spanning-tree parent's correction, points created since their reference
// keyframe's.
void WriteBackFollowing(MapBundleJob* job);

}  // namespace abslam::loop
