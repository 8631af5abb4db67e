abslam_test(NAME test_sim_shake
  SOURCES shake_test.cc
  DEPS sim_shake slam_io opencv_features2d
  LABELS unit)
