# abslam realism: the realism statistics library (tools/realism) and its subcommand.
if(NOT TARGET abslam_plot)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/plot ${CMAKE_CURRENT_BINARY_DIR}/plot)
endif()
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/realism ${CMAKE_CURRENT_BINARY_DIR}/realism)
target_sources(abslam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/abslam/cmd_realism.cc)
target_link_libraries(abslam PRIVATE abslam_realism)
