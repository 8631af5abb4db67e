# slam_io: sequence readers (this project / EuRoC, TUM, KITTI), ORB-SLAM3 settings, trajectory
# and statistics writers.
abslam_module(NAME slam_io
  SOURCES text_util.cc calibration_readers.cc settings.cc sequence.cc trajectory_io.cc
  DEPS slam_feature slam_geometry slam_util opencv_core opencv_imgcodecs yaml-cpp spdlog::spdlog)
