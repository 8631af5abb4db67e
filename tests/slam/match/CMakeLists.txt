abslam_test(NAME test_slam_match SOURCES orb_matcher_test.cc DEPS slam_match LABELS unit)
