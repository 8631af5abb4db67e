abslam_test(NAME test_eval
  SOURCES trajectory_test.cc alignment_test.cc metrics_test.cc evaluate_test.cc frames_test.cc
          drift_test.cc
  DEPS slam_eval nlohmann_json::nlohmann_json
  LABELS unit)
