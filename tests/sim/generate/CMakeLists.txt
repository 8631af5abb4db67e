# Runs the abslam binary (built by the tools/ target): bad-input matrix, determinism, SIGINT.
abslam_test(NAME test_sim_generate SOURCES generate_test.cc DEPS LABELS unit)
add_dependencies(test_sim_generate abslam)
