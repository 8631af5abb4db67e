# abslam suite, stress and shake: libraries abslam_suite (tools/suite) and sim_shake (sim/shake),
# both added by their parents' CMakeLists.
target_link_libraries(abslam PRIVATE abslam_suite sim_shake)
