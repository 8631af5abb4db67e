# Scenario schema, strict YAML parsing, defaults, resolved output (docs/formats.md).
abslam_module(NAME sim_scenario
  SOURCES scenario.cc
  DEPS Eigen3::Eigen yaml-cpp slam_util)
