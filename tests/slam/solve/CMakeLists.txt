abslam_test(NAME test_solve SOURCES two_view_test.cc pnp_test.cc DEPS slam_solve LABELS unit)
