// Helpers for the eval tests: random poses and similarity transforms, seeded.
#pragma once

#include <random>

#include "slam/eval/trajectory.h"
#include "slam/geometry/rigid3.h"

namespace abslam::eval::testing {

inline Eigen::Quaterniond RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

inline Sim3d RandomSim3(std::mt19937& rng) {
  std::uniform_real_distribution<double> log_scale(-2.0, 2.0), t(-50.0, 50.0);
  return Sim3d(std::exp(log_scale(rng)), RandomRotation(rng),
               Eigen::Vector3d(t(rng), t(rng), t(rng)));
}

// A wandering 3D trajectory at 30 Hz with n poses, metres.
inline Trajectory RandomTrajectory(std::mt19937& rng, size_t n, const std::string& name = "gt") {
  Trajectory t;
  t.name = name;
  std::normal_distribution<double> step(0.0, 0.05), turn(0.0, 0.03);
  Eigen::Vector3d p(0, 0, 0), v(1.0, 0.0, 0.0);
  Eigen::Quaterniond q = RandomRotation(rng);
  for (size_t i = 0; i < n; ++i) {
    t.Add(100.0 + i / 30.0, Rigid3d(q, p));
    v += Eigen::Vector3d(step(rng), step(rng), 0.3 * step(rng));
    p += v / 30.0 * 10.0;
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ())) *
         Eigen::Quaterniond(Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitX())))
            .normalized();
  }
  return t;
}

inline Trajectory Transformed(const Trajectory& in, const Sim3d& s, const std::string& name) {
  Trajectory out;
  out.name = name;
  for (size_t i = 0; i < in.size(); ++i) out.Add(in.timestamps_s[i], s.Apply(in.world_from_cam[i]));
  return out;
}

}  // namespace abslam::eval::testing
