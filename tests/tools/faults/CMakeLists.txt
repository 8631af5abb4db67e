# Fault injection into copies of the real KITTI clip (`run` keeps going and resumes
# tracking), interrupted `generate` and a killed-then-resumed `suite`.
abslam_test(NAME test_faults
  SOURCES faults_test.cc
  DEPS opencv_core opencv_imgcodecs
  LABELS scenario)
add_dependencies(test_faults abslam)
target_include_directories(test_faults PRIVATE ${PROJECT_SOURCE_DIR})
abslam_test(NAME test_interrupt
  SOURCES interrupt_test.cc
  DEPS nlohmann_json::nlohmann_json
  LABELS scenario)
add_dependencies(test_interrupt abslam)
target_include_directories(test_interrupt PRIVATE ${PROJECT_SOURCE_DIR})
