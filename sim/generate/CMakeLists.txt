# sim_generate: the simulator's frame loop as a library (GenerateSequence), the image source
# (renderer or placeholders), the post-render image stages and the preview sink.
abslam_module(NAME sim_generate
  SOURCES cpu_time.cc generate.cc image_source.cc image_stage.cc preview_sink.cc
  DEPS sim_scenario sim_road sim_physics sim_sensors sim_render sim_writer slam_geometry slam_util
       ${OpenCV_LIBS} spdlog::spdlog Threads::Threads)
