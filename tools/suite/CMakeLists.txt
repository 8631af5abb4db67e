# abslam_suite: job model, process runner, scheduler, cache, baseline, shards, merge and the
# report writers behind `abslam suite` and `abslam stress` (issue 8).
abslam_module(NAME abslam_suite
  SOURCES job.cc process.cc results.cc runner.cc report.cc stress.cc suite.cc
  DEPS sim_scenario slam_feature slam_io slam_util nlohmann_json::nlohmann_json spdlog::spdlog yaml-cpp Threads::Threads)
target_compile_definitions(abslam_suite PRIVATE ABSLAM_VERSION="${PROJECT_VERSION}"
  ABSLAM_SOURCE_TREE="${PROJECT_SOURCE_DIR}")
