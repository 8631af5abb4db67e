# Camera sampling at mid-exposure, IMU synthesis, ground truth.
abslam_module(NAME sim_sensors
  SOURCES sensors.cc
  DEPS Eigen3::Eigen sim_physics sim_road sim_scenario slam_geometry slam_util)
