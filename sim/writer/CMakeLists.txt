# The sequence folder of SPEC.md section 3, written atomically, PNGs encoded on a thread.
abslam_module(NAME sim_writer
  SOURCES sha256.cc sequence_writer.cc
  DEPS opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads
       sim_sensors slam_geometry slam_util)
