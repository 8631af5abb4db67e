abslam_module(NAME slam_util
  SOURCES error.cc atomic_file.cc
  DEPS spdlog::spdlog)
