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

# SLAM systems as plug-ins: the stand-in system (a small program writing a known Sim(3) of the
# ground truth in several formats and misbehaving on request), system files, outcomes,
# aggregation, and the ATE through the plug-in against `abslam eval`.
add_executable(standin_system standin_system.cc)
target_link_libraries(standin_system PRIVATE Eigen3::Eigen)
abslam_test(NAME test_tools_suite_systems
  SOURCES systems_test.cc
  DEPS abslam_suite slam_util
  LABELS unit)
target_compile_definitions(test_tools_suite_systems PRIVATE
  STANDIN_SYSTEM="$<TARGET_FILE:standin_system>" REAL_ABSLAM="$<TARGET_FILE:abslam>")
add_dependencies(test_tools_suite_systems standin_system abslam)
# Variants of the built-in modes: system files with `builtin:` and a settings overlay.
abslam_test(NAME test_tools_suite_variants
  SOURCES variants_test.cc
  DEPS abslam_suite slam_util
  LABELS unit)
abslam_test(NAME test_tools_progress
  SOURCES progress_test.cc
  DEPS abslam_suite
  LABELS unit)
# The real ORB-SLAM3 and DSO, when they are on the machine (skipped with the reason otherwise).
add_test(NAME suite_real_systems
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/real_systems.sh $<TARGET_FILE:abslam> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(suite_real_systems PROPERTIES LABELS scenario SKIP_RETURN_CODE 77 TIMEOUT 3600)
