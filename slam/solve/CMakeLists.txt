# Module slam_solve: two-view initialisation (H/F RANSAC, decompositions), PnP RANSAC, triangulation.
abslam_module(NAME slam_solve
  SOURCES epipolar.cc two_view.cc pnp.cc triangulation.cc
  DEPS Eigen3::Eigen opencv_core opencv_calib3d slam_geometry slam_util)
