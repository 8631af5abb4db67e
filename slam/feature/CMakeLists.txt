# slam_feature: grey conversion, Gaussian filter, image pyramid, ORB extractor with quadtree spread.
abslam_module(NAME slam_feature
  SOURCES preprocess.cc brief_pattern.cc quadtree.cc orb_extractor.cc extraction_ahead.cc
  DEPS slam_geometry slam_util opencv_core opencv_imgproc opencv_features2d)
