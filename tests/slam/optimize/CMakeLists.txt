abslam_test(NAME test_optimize SOURCES reprojection_cost_test.cc optimizer_test.cc DEPS slam_optimize LABELS unit)
