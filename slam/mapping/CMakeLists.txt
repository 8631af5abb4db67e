# slam_mapping: the local mapping stage.
abslam_module(NAME slam_mapping
  SOURCES local_mapper.cc local_ba.cc
  DEPS slam_match slam_optimize slam_solve slam_map slam_geometry slam_util spdlog::spdlog)
