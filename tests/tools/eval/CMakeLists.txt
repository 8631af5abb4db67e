abslam_test(NAME test_eval_cli
  SOURCES eval_cli_test.cc
  DEPS slam_util nlohmann_json::nlohmann_json PkgConfig::CAIRO
  LABELS unit)
add_dependencies(test_eval_cli abslam)
abslam_test(NAME test_plot
  SOURCES plot_test.cc
  DEPS abslam_plot abslam_eval_plot PkgConfig::CAIRO
  LABELS unit)
