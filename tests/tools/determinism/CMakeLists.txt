# Deterministic runs are byte-identical (real KITTI slice and a generated sequence), and
# the threaded runner stays within a tolerance of the deterministic one.
abslam_test(NAME test_determinism
  SOURCES determinism_test.cc
  DEPS nlohmann_json::nlohmann_json
  LABELS scenario)
add_dependencies(test_determinism abslam)
target_include_directories(test_determinism PRIVATE ${PROJECT_SOURCE_DIR})
