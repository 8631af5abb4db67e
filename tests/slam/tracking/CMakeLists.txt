abslam_test(NAME test_slam_tracking SOURCES synthetic_tracking_test.cc DEPS slam_tracking slam_mapping slam_eval LABELS unit)
