abslam_test(NAME test_sim_physics SOURCES physics_test.cc DEPS sim_physics LABELS unit)
