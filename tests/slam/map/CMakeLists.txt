abslam_test(NAME test_slam_map SOURCES map_test.cc map_lock_test.cc DEPS slam_map LABELS unit)
