# Route spline, road surface with bumps and roughness; render mesh = collision mesh.
abslam_module(NAME sim_road
  SOURCES road_path.cc road.cc
  DEPS Eigen3::Eigen opencv_core sim_geometry sim_scenario slam_geometry slam_util)
