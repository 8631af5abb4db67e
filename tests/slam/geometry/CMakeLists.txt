abslam_test(NAME test_geometry SOURCES geometry_test.cc DEPS slam_geometry)
