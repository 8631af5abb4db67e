abslam_test(NAME test_tools_suite
  SOURCES suite_test.cc
  DEPS abslam_suite slam_util
  LABELS unit)

# Exit codes and messages of the CLI on bad input, through the real binary (stand-in subcommands).
add_test(NAME suite_cli_exit_codes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:abslam>
          ${CMAKE_CURRENT_SOURCE_DIR}/fake_abslam.sh)
set_tests_properties(suite_cli_exit_codes PROPERTIES LABELS unit)

# The real pipeline: a short suite in the default run, the full one under the `full` label.
add_test(NAME suite_short
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/suite_short.sh $<TARGET_FILE:abslam> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR} short)
set_tests_properties(suite_short PROPERTIES LABELS scenario SKIP_RETURN_CODE 77 TIMEOUT 1200)
add_test(NAME suite_full
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/suite_short.sh $<TARGET_FILE:abslam> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR} full)
set_tests_properties(suite_full PROPERTIES LABELS full SKIP_RETURN_CODE 77 TIMEOUT 3600)
