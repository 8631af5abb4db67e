# The abslam executable: thin mains over the libraries. Each subcommand is one file.
add_executable(abslam
  abslam/main.cc
  abslam/cmd_generate.cc
  abslam/cmd_run.cc
  abslam/cmd_eval.cc
  abslam/cmd_suite.cc
  abslam/cmd_stress.cc
  abslam/cmd_shake.cc)
target_compile_options(abslam PRIVATE ${ABSLAM_WARNINGS})
target_include_directories(abslam PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(abslam PRIVATE CLI11::CLI11 spdlog::spdlog slam_util)
# Tools link more libraries as subcommands land: see tools/abslam/*.cmake
file(GLOB ABSLAM_TOOL_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/abslam/*.cmake)
foreach(part ${ABSLAM_TOOL_PARTS})
  include(${part})
endforeach()
# Binary lands at build/abslam as SPEC.md section 1 fixes.
set_target_properties(abslam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Asset tool of the renderer (owner: simrender).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/make_scenes/CMakeLists.txt)
  add_subdirectory(make_scenes)
endif()
