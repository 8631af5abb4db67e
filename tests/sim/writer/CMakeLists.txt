abslam_test(NAME test_sim_writer SOURCES writer_test.cc DEPS sim_writer slam_io opencv_core LABELS unit)
abslam_test(NAME test_sim_png_encoder SOURCES png_encoder_test.cc DEPS sim_writer opencv_core
            opencv_imgcodecs LABELS unit)
