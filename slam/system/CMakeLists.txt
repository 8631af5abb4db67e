# slam_system: wires tracking and mapping; sequential and threaded runners; the settings keys.
abslam_module(NAME slam_system
  SOURCES system.cc system_options.cc settings_keys.cc mapping_cost_model.cc
  DEPS slam_loop slam_tracking slam_mapping slam_io slam_map slam_util Threads::Threads spdlog::spdlog)
