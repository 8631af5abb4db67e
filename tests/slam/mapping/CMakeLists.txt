abslam_test(NAME test_slam_mapping SOURCES triangulation_search_test.cc DEPS slam_match slam_map LABELS unit)
abslam_test(NAME test_slam_flow_links SOURCES flow_links_test.cc DEPS slam_mapping slam_map LABELS unit)
abslam_test(NAME test_slam_local_ba_guard SOURCES local_ba_guard_test.cc DEPS slam_mapping slam_map LABELS unit)
