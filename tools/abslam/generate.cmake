# abslam generate: the simulator libraries, and the renderer when it is part of the build.
target_link_libraries(abslam PRIVATE sim_scenario sim_road sim_physics sim_sensors sim_writer)
target_compile_definitions(abslam PRIVATE ABSLAM_DEFAULT_SCENES_ROOT="${PROJECT_SOURCE_DIR}/scenes")
if(TARGET sim_render)
  target_link_libraries(abslam PRIVATE sim_render)
  target_compile_definitions(abslam PRIVATE ABSLAM_HAVE_SIM_RENDER=1)
endif()
