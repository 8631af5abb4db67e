# Module slam_place: place recognition over the keyframes of every map (no vocabulary file).
abslam_module(NAME slam_place
  SOURCES place_index.cc place_verifier.cc temporal_consistency.cc
  DEPS opencv_core opencv_calib3d slam_map slam_util)
