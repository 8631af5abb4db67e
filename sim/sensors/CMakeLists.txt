# Camera sampling at mid-exposure, IMU synthesis, ground truth; the camera model on top of the
# render: lens distortion (remap of a wider render), photometric chain, auto-exposure, presets.
abslam_module(NAME sim_sensors
  SOURCES sensors.cc lens_model.cc lens_remap.cc photometric_chain.cc auto_exposure.cc
    camera_model.cc
  DEPS Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs sim_physics sim_road sim_scenario
       slam_geometry slam_util)
