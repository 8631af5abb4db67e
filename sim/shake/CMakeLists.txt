# sim_shake: exact shaken copies of recorded sequences (`abslam shake`).
abslam_module(NAME sim_shake
  SOURCES vibration.cc shake.cc
  DEPS slam_io slam_geometry slam_util opencv_core opencv_imgproc opencv_imgcodecs Eigen3::Eigen
       nlohmann_json::nlohmann_json spdlog::spdlog)
