# sim_render: OSMesa off-screen renderer, scene loading (assimp), lighting, weather, blur, noise.
# Link only OSMesa for GL (never libGL / OpenGL::GL, which needs a display: docs/simulator.md).
abslam_module(NAME sim_render
  SOURCES
    appearance.cc
    closed_surfaces.cc
    contact_sheet.cc
    gl_context.cc
    gl_passes.cc
    gl_renderer.cc
    gl_setup.cc
    gl_upload.cc
    gl_util.cc
    procedural.cc
    render_lane.cc
    render_process.cc
    road_lod.cc
    road_scene.cc
    scene_description.cc
    scene_loader.cc
    scene_renderer.cc
    sensor_encode.cc
    synthetic_road.cc
  DEPS PkgConfig::OSMESA assimp::assimp yaml-cpp ${OpenCV_LIBS} Eigen3::Eigen sim_geometry slam_geometry
       slam_util spdlog::spdlog Threads::Threads)
