abslam_test(NAME test_sim_writer SOURCES writer_test.cc DEPS sim_writer slam_io opencv_core LABELS unit)
