abslam_test(NAME test_render_projection SOURCES projection_test.cc DEPS sim_render LABELS unit)
