# abslam generate: the simulator's generation library (sim/generate) and the sequence writer.
target_link_libraries(abslam PRIVATE sim_generate sim_scenario sim_writer)
target_compile_definitions(abslam PRIVATE ABSLAM_DEFAULT_SCENES_ROOT="${PROJECT_SOURCE_DIR}/scenes")
