abslam_test(NAME test_tools_suite
  SOURCES suite_test.cc
  DEPS abslam_suite slam_util
  LABELS unit)
