# Libraries of the tools: plotting (tools/plot) and the suite harness (tools/suite).
add_subdirectory(plot)
add_subdirectory(suite)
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
# The libraries each subcommand links: tools/abslam/<subcommand>.cmake
file(GLOB ABSLAM_TOOL_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/abslam/*.cmake)
foreach(part ${ABSLAM_TOOL_PARTS})
  include(${part})
endforeach()
# The binary lands at build/abslam, where the docs, tests and scripts expect it.
set_target_properties(abslam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Asset tool of the renderer: writes the meshes and textures under scenes/.
add_subdirectory(make_scenes)
