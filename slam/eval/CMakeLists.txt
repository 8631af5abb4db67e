# Module slam_eval: evo-compatible trajectory evaluation (ATE, RPE, completion).
abslam_module(NAME slam_eval
  SOURCES trajectory.cc alignment.cc metrics.cc evaluate.cc frames.cc drift.cc
  DEPS Eigen3::Eigen slam_geometry slam_io slam_util)
