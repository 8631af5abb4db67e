# libFuzzer targets of the input parsers, added by the top level only with -DABSLAM_FUZZ=ON and clang.
# Configure with: CC=clang CXX=clang++ cmake -DABSLAM_FUZZ=ON -DABSLAM_SANITIZE=ON ...
# (tools/ci/fuzz.sh does it). Seeds: fuzz/corpus/<target>/; crashes found: fuzz/regressions/<target>/,
# both replayed by the test test_fuzz_replay (tests/tools/badinput) in every build.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "ABSLAM_FUZZ needs clang (libFuzzer); fuzz targets skipped with ${CMAKE_CXX_COMPILER_ID}")
  return()
endif()

set(ABSLAM_FUZZ_LIBS sim_scenario slam_eval slam_io slam_util abslam_suite)
# Coverage feedback inside the libraries under test (their own targets, this build only).
foreach(lib ${ABSLAM_FUZZ_LIBS})
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

add_library(abslam_fuzz_entry STATIC fuzz_entry.cc)
target_include_directories(abslam_fuzz_entry PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(abslam_fuzz_entry PRIVATE ${ABSLAM_WARNINGS} -fsanitize=fuzzer-no-link)
target_link_libraries(abslam_fuzz_entry PUBLIC ${ABSLAM_FUZZ_LIBS} spdlog::spdlog)

set(ABSLAM_FUZZ_TARGETS
  scenario:FuzzScenario
  tum_trajectory:FuzzTumTrajectory
  settings_yaml:FuzzSettingsYaml
  euroc_sensor_yaml:FuzzEurocSensorYaml
  kitti_calib:FuzzKittiCalib
  results_json:FuzzResultsJson)
foreach(pair ${ABSLAM_FUZZ_TARGETS})
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 entry)
  add_executable(fuzz_${name} fuzz_main.cc)
  target_compile_definitions(fuzz_${name} PRIVATE ABSLAM_FUZZ_ENTRY=${entry})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE abslam_fuzz_entry)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
add_custom_target(fuzz_all DEPENDS fuzz_scenario fuzz_tum_trajectory fuzz_settings_yaml
  fuzz_euroc_sensor_yaml fuzz_kitti_calib fuzz_results_json)
