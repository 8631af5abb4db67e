# The bad-input matrix over every abslam subcommand, and the replay of the committed
# fuzz inputs (fuzz/corpus, fuzz/regressions) through the fuzz entry points in the normal build.
abslam_test(NAME test_badinput
  SOURCES badinput_test.cc
  DEPS Threads::Threads
  LABELS unit)
add_dependencies(test_badinput abslam)
target_include_directories(test_badinput PRIVATE ${PROJECT_SOURCE_DIR})
abslam_test(NAME test_fuzz_replay
  SOURCES fuzz_replay_test.cc ${PROJECT_SOURCE_DIR}/fuzz/fuzz_entry.cc
  DEPS sim_scenario slam_eval slam_io slam_util abslam_suite spdlog::spdlog
  LABELS unit)
