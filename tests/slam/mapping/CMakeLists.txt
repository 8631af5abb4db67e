abslam_test(NAME test_slam_mapping SOURCES triangulation_search_test.cc DEPS slam_match slam_map LABELS unit)
