# Runs the abslam binary (built by the tools/ target): bad-input matrix, determinism, SIGINT.
abslam_test(NAME test_sim_generate SOURCES generate_test.cc DEPS LABELS unit)
add_dependencies(test_sim_generate abslam)
# Rendered generation (OSMesa): short, but not a unit test.
abslam_test(NAME test_sim_generate_render SOURCES generate_render_test.cc DEPS slam_io opencv_core LABELS scenario)
add_dependencies(test_sim_generate_render abslam)
# The generation library without the binary: an in-memory sink, placeholder images.
abslam_test(NAME test_sim_generate_library SOURCES generate_library_test.cc DEPS sim_generate LABELS unit)
