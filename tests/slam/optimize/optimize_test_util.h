// Synthetic scenes for the optimiser tests and benchmarks: a camera strip looking at a point cloud.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"
#include "slam/optimize/bundle_adjuster.h"

namespace abslam::testing_util {

inline PinholeCamera TestCamera() {
  PinholeCamera cam;
  cam.width = 640;
  cam.height = 480;
  cam.fx = 500;
  cam.fy = 505;
  cam.cx = 319.5;
  cam.cy = 239.5;
  return cam;
}

// num_poses cameras along x (0.3 m apart, small rotations), looking down +z at points 4-12 m away.
// Every point is observed by each camera that sees it inside the image. Noise in pixels.
inline BaProblem MakeBaScene(int num_poses, int num_points, double noise_px, uint64_t seed,
                             std::vector<Rigid3d>* true_poses,
                             std::vector<Eigen::Vector3d>* true_points) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const PinholeCamera cam = TestCamera();
  BaProblem problem;
  true_poses->clear();
  true_points->clear();
  for (int i = 0; i < num_poses; ++i) {
    const Eigen::Vector3d position(0.3 * i, 0.02 * std::sin(i), 0.05 * i);
    const Eigen::Quaterniond world_q_cam(
        Eigen::AngleAxisd(0.02 * i, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()));
    const Rigid3d world_from_cam(world_q_cam, position);
    true_poses->push_back(world_from_cam.Inverse());
    problem.poses.push_back({true_poses->back(), false});
  }
  const double span = 0.3 * (num_poses - 1);
  for (int j = 0; j < num_points; ++j) {
    const double z = 4.0 + 8.0 * u01(rng);
    const Eigen::Vector3d p(span * 0.5 + (u01(rng) - 0.5) * 1.2 * z, (u01(rng) - 0.5) * 0.9 * z, z);
    true_points->push_back(p);
    problem.points.push_back({p, false});
    for (int i = 0; i < num_poses; ++i) {
      const Eigen::Vector3d pc = (*true_poses)[i] * p;
      if (pc.z() < 0.5) continue;
      const Eigen::Vector2d uv = cam.ProjectUnchecked(pc);
      if (!cam.InImage(uv)) continue;
      BaProblem::Observation obs;
      obs.pose = i;
      obs.point = j;
      const int octave = static_cast<int>(rng() % 3);
      const double scale = std::pow(1.2, octave);
      obs.uv = uv + noise_px * scale * Eigen::Vector2d(gauss(rng), gauss(rng));
      obs.inv_sigma2 = 1.0 / (scale * scale);
      problem.observations.push_back(obs);
    }
  }
  return problem;
}

// Perturbs the non-fixed poses (rotation ~rot_rad, translation ~trans_m) and points (~point_m).
inline void Perturb(BaProblem* problem, double rot_rad, double trans_m, double point_m,
                    uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (auto& pose : problem->poses) {
    if (pose.fixed) continue;
    const Eigen::Vector3d w(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d t(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Quaterniond dq(Eigen::AngleAxisd(rot_rad * w.norm(), w.normalized()));
    pose.cam_from_world =
        Rigid3d(dq * pose.cam_from_world.rotation, pose.cam_from_world.translation + trans_m * t);
  }
  for (auto& point : problem->points) {
    if (point.fixed) continue;
    point.p_in_world += point_m * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
  }
}

}  // namespace abslam::testing_util
