abslam_test(NAME test_realism SOURCES realism_test.cc DEPS abslam_realism LABELS unit)
