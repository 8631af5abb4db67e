abslam_test(NAME test_feature SOURCES orb_extractor_test.cc preprocess_test.cc extraction_ahead_test.cc
  DEPS slam_feature opencv_imgcodecs opencv_calib3d)
