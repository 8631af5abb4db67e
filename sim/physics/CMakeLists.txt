# Bullet world, raycast vehicle presets, driver, mount vibration.
# Bullet's double-precision build (pkg-config bullet-float64, BT_USE_DOUBLE_PRECISION): ground
# truth and the IMU are derived from Bullet's state, and float positions 200 m from the origin
# carry ~15 um steps that turn into ~1 m/s^2 of noise in second differences. The define stays
# PRIVATE: no Bullet type appears in a public header.
pkg_check_modules(BULLET64 REQUIRED bullet-float64)
abslam_module(NAME sim_physics
  SOURCES vehicle_preset.cc mount_vibration.cc vehicle_sim.cc
  DEPS Eigen3::Eigen sim_road sim_scenario slam_geometry slam_util)
target_include_directories(sim_physics PRIVATE ${BULLET64_INCLUDE_DIRS})
target_compile_options(sim_physics PRIVATE ${BULLET64_CFLAGS_OTHER})
target_link_libraries(sim_physics PRIVATE ${BULLET64_LIBRARIES})
