abslam_test(NAME test_flow SOURCES flow_test.cc klt_test.cc klt_backend_test.cc DEPS slam_match opencv_video opencv_imgcodecs)
