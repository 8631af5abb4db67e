# suite, stress and shake subcommands (issue 8): libraries abslam_suite (tools/suite) and
# sim_shake (sim/shake). Both folders are added here so that no other CMake file needs an edit;
# the guards keep this valid if a parent list adds them later.
if(NOT TARGET abslam_suite)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tools/suite ${PROJECT_BINARY_DIR}/tools/suite)
endif()
if(NOT TARGET sim_shake AND EXISTS ${PROJECT_SOURCE_DIR}/sim/shake/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/sim/shake ${PROJECT_BINARY_DIR}/sim/shake)
endif()
target_link_libraries(abslam PRIVATE abslam_suite)
if(TARGET sim_shake)
  target_link_libraries(abslam PRIVATE sim_shake)
endif()
