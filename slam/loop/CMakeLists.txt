# Module slam_loop: loop closing and map merging (Sim(3) solver, essential graph).
abslam_module(NAME slam_loop
  SOURCES sim3_solver.cc essential_graph.cc map_bundle.cc path_distance.cc loop_closer.cc
  DEPS Ceres::ceres Eigen3::Eigen slam_place slam_optimize slam_map slam_geometry slam_util spdlog::spdlog)
