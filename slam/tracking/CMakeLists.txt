# slam_tracking: the per-frame tracking stage and its parts (docs/tracking.md).
abslam_module(NAME slam_tracking
  SOURCES tracker.cc tracking_options.cc track_output.cc motion_model.cc local_map_search.cc
          initializer.cc flow_path.cc flow_path_track.cc flow_seeds.cc lost_frame_recovery.cc
          relocalizer.cc frame_pose.cc
  DEPS slam_match slam_optimize slam_solve slam_map slam_feature slam_geometry slam_util spdlog::spdlog)
