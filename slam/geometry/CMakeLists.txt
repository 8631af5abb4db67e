abslam_module(NAME slam_geometry
  SOURCES camera.cc point_alignment.cc
  DEPS Eigen3::Eigen slam_util)
