# The sequence folder of docs/formats.md, written atomically, PNGs encoded on a thread.
find_package(ZLIB REQUIRED)  # adler32 and crc32 of the own PNG encoder (png_encoder.cc)
abslam_module(NAME sim_writer
  SOURCES sha256.cc png_encoder.cc sequence_writer.cc
  DEPS opencv_core opencv_imgcodecs ZLIB::ZLIB nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads
       sim_sensors slam_geometry slam_util)
# OpenSSL's SHA-256 (libssl-dev) for the manifest hashes; the built-in one is the fallback.
find_package(OpenSSL QUIET)
if(OpenSSL_FOUND)
  target_link_libraries(sim_writer PRIVATE OpenSSL::Crypto)
  target_compile_definitions(sim_writer PRIVATE ABSLAM_HAVE_OPENSSL=1)
endif()
