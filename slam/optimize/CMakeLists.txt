# Module slam_optimize: pose-only optimisation and bundle adjustment (Ceres, analytic Jacobians).
abslam_module(NAME slam_optimize
  SOURCES reprojection_cost.cc pose_optimizer.cc bundle_adjuster.cc
  DEPS Ceres::ceres Eigen3::Eigen slam_geometry slam_util)
