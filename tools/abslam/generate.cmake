# abslam generate: the simulator's generation library (sim/generate) and the sequence writer.
target_link_libraries(abslam PRIVATE sim_generate sim_scenario sim_writer)
# Scene lookup (scene_paths.h): the install prefix's share/abslam/scenes, found from the
# executable's folder, and the source tree's scenes/ as the last resort.
include(GNUInstallDirs)
file(RELATIVE_PATH ABSLAM_BIN_TO_DATA ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR})
target_sources(abslam PRIVATE ${CMAKE_CURRENT_LIST_DIR}/scene_paths.cc)
target_compile_definitions(abslam PRIVATE ABSLAM_DEFAULT_SCENES_ROOT="${PROJECT_SOURCE_DIR}/scenes"
                                          ABSLAM_INSTALL_BIN_TO_DATA="${ABSLAM_BIN_TO_DATA}")
