# Deterministic asset tool: writes scenes/town, scenes/campus and scenes/street (OBJ + MTL + PNG +
# scene.yaml).
add_executable(make_scenes make_scenes.cc mesh_writer.cc scene_textures.cc street_clutter.cc)
target_compile_options(make_scenes PRIVATE ${ABSLAM_WARNINGS})
target_include_directories(make_scenes PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(make_scenes PRIVATE sim_render slam_util ${OpenCV_LIBS} Eigen3::Eigen spdlog::spdlog)
