abslam_test(NAME test_sim_road SOURCES road_test.cc DEPS sim_road LABELS unit)
