abslam_test(NAME test_io
  SOURCES sequence_test.cc settings_test.cc trajectory_io_test.cc
  DEPS slam_io opencv_imgcodecs)
