# abslam eval: evaluation library, plotting library (tools/plot) and the trajectory figure.
if(NOT TARGET abslam_plot)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/plot ${CMAKE_CURRENT_BINARY_DIR}/plot)
endif()
target_link_libraries(abslam PRIVATE slam_eval abslam_plot abslam_eval_plot)
