// The loop stage's copied-out bundle adjustment: a global job holds every keyframe (the map's
// first fixed) and every point seen twice; written back, the job's keyframes and points take
// the solution, and a keyframe and a point left out of the job (created while it was solved)
// follow their parent's and reference keyframe's correction.
#include "slam/loop/map_bundle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/slam/loop/corridor.h"

namespace abslam::loop {
namespace {

Rigid3d CorridorPose(int k) {
  const Eigen::Vector3d c(0.6 * std::sin(0.05 * k), 0.0, 0.5 * k);
  return Rigid3d(Eigen::Matrix3d::Identity(), c).Inverse();
}

TEST(MapBundleJob, GlobalJobAndWriteBackFollowingMovesLateKeyFramesWithTheirParents) {
  const testing_world::World world = testing_world::MakeWorld(3, 8000, 70.0);
  Atlas atlas;
  LoopCloserOptions off;
  off.enable = false;
  LoopCloser closer(off);
  Map* map = testing_corridor::BuildMap(world, CorridorPose, &atlas, 0, 30, 1, &closer);
  ASSERT_GE(map->NumKeyFrames(), 3);
  MapBundleJob job = BuildMapBundleJob(map, nullptr);
  ASSERT_EQ(job.kfs.size(), map->KeyFrames().size());
  int fixed = 0;
  for (const BaProblem::Pose& p : job.problem.poses) fixed += p.fixed;
  EXPECT_EQ(fixed, 1);
  EXPECT_TRUE(job.problem.poses[job.pose_index.at(map->origin())].fixed);
  for (MapPoint* p : job.points) EXPECT_GE(p->NumObservations(), 2);
  // The last keyframe and one of its points count as created during the solve.
  KeyFrame* late = job.kfs.back();
  ASSERT_NE(late->parent(), nullptr);
  ASSERT_NE(late->parent(), map->origin());
  job.pose_index.erase(late);
  job.kfs.pop_back();
  job.problem.poses.pop_back();
  MapPoint* late_point = nullptr;
  for (size_t i = 0; i < job.points.size(); ++i) {
    KeyFrame* ref = job.points[i]->reference_kf();
    if (ref && ref != late && ref != map->origin()) {
      late_point = job.points[i];
      job.points.erase(job.points.begin() + i);
      job.problem.points.erase(job.problem.points.begin() + i);
      break;
    }
  }
  ASSERT_NE(late_point, nullptr);
  // The "solution": the world of every free keyframe and point moved by one rigid motion.
  const Rigid3d new_from_old(Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY())),
                             Eigen::Vector3d(0.3, -0.1, 0.2));
  std::map<KeyFrame*, Eigen::Vector3d, ById> centre_before;
  for (KeyFrame* k : map->KeyFrames()) centre_before[k] = k->CameraCenter();
  const Eigen::Vector3d late_point_before = late_point->position();
  for (BaProblem::Pose& p : job.problem.poses) {
    if (!p.fixed) p.cam_from_world = p.cam_from_world * new_from_old.Inverse();
  }
  for (BaProblem::Point& p : job.problem.points) p.p_in_world = new_from_old * p.p_in_world;
  WriteBackFollowing(&job);
  for (KeyFrame* k : map->KeyFrames()) {
    const Eigen::Vector3d expected =
        k == map->origin() ? centre_before[k] : new_from_old * centre_before[k];
    EXPECT_LT((k->CameraCenter() - expected).norm(), 1e-9) << "keyframe " << k->id();
  }
  EXPECT_LT((late_point->position() - new_from_old * late_point_before).norm(), 1e-9);
}

}  // namespace
}  // namespace abslam::loop
