abslam_test(NAME test_sim_sensors SOURCES sensors_test.cc DEPS sim_sensors LABELS unit)
abslam_test(NAME test_sim_camera_model
  SOURCES lens_test.cc photometric_test.cc auto_exposure_test.cc camera_scenario_test.cc
  DEPS sim_sensors LABELS unit)
# Rendered generation with the camera model and a SLAM run on it: short, but not a unit test.
abslam_test(NAME test_sim_camera_generate SOURCES camera_generate_test.cc DEPS slam_io slam_feature
  LABELS scenario)
add_dependencies(test_sim_camera_generate abslam)
