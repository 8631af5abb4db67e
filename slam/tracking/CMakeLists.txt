# slam_tracking: the per-frame tracking stage. Owner: slamcore.
abslam_module(NAME slam_tracking
  SOURCES tracker.cc tracker_init.cc tracker_reloc.cc tracker_recover.cc tracker_flow.cc frame_pose.cc
  DEPS slam_match slam_optimize slam_solve slam_map slam_feature slam_geometry slam_util spdlog::spdlog)
