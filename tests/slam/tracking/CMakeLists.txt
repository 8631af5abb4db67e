abslam_test(NAME test_slam_tracking SOURCES synthetic_tracking_test.cc DEPS slam_tracking slam_mapping slam_eval LABELS unit COST 30)
abslam_test(NAME test_slam_tracking_parts SOURCES parts_test.cc flow_parts_test.cc DEPS slam_tracking slam_mapping LABELS unit COST 19)
