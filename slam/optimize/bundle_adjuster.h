// Local and global bundle adjustment over a plain problem description, so the optimiser
// knows nothing about the map's classes. Ceres, Levenberg-Marquardt, sparse Schur.
// Poses are cam_from_world; points are in world; pixels undistorted; one pinhole camera.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <vector>

#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam {

struct BaProblem {
  struct Pose {
    Rigid3d cam_from_world;
    bool fixed = false;
  };
  struct Point {
    Eigen::Vector3d p_in_world;
    bool fixed = false;
  };
  struct Observation {
    int pose = 0;   // index into poses
    int point = 0;  // index into points
    Eigen::Vector2d uv;
    double inv_sigma2 = 1.0;
  };
  std::vector<Pose> poses;
  std::vector<Point> points;
  std::vector<Observation> observations;
};

struct BaOptions {
  int max_iterations = 10;
  // Relative cost decrease below which LM stops early (Ceres' function_tolerance).
  double function_tolerance = 1e-6;
  bool robust = true;
  double huber_delta = 2.447651936;  // sqrt(5.991)
  // Polled between iterations; when it turns true the solve stops early (a new keyframe came).
  const std::atomic<bool>* abort = nullptr;
  // Reduced camera system solved densely up to this many variable poses, sparse (SuiteSparse)
  // above.
  int dense_schur_max_poses = 60;
  void Check() const;
};

struct BaSummary {
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  bool aborted = false;
  // Per observation after the solve: chi2 = squared whitened error, and whether depth > 0.
  std::vector<double> chi2;
  std::vector<bool> positive_depth;
};

// Updates problem->poses and problem->points in place.
BaSummary SolveBundleAdjustment(const PinholeCamera& camera, BaProblem* problem,
                                const BaOptions& options = {});

}  // namespace abslam
