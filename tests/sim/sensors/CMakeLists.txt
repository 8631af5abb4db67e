abslam_test(NAME test_sim_sensors SOURCES sensors_test.cc DEPS sim_sensors LABELS unit)
