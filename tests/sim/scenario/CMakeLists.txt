abslam_test(NAME test_sim_scenario SOURCES scenario_test.cc DEPS sim_scenario LABELS unit)
