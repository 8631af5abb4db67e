# abslam_suite: job model, SLAM systems as plug-ins (system files, process runner, output
# normalisation, aggregation), scheduler, cache, baseline, shards, merge, progress display and
# the report writers behind `abslam suite` and `abslam stress` (docs/systems.md).
abslam_module(NAME abslam_suite
  SOURCES aggregate.cc job.cc process.cc progress.cc record.cc results.cc runner.cc report.cc report_meta.cc stress.cc
          suite.cc system.cc system_inputs.cc system_output.cc system_run.cc
  DEPS sim_scenario sim_writer slam_eval slam_feature slam_io slam_util nlohmann_json::nlohmann_json
       spdlog::spdlog yaml-cpp Threads::Threads)
target_compile_definitions(abslam_suite PRIVATE ABSLAM_VERSION="${PROJECT_VERSION}"
  ABSLAM_SOURCE_TREE="${PROJECT_SOURCE_DIR}")
# The generator fingerprint (cmake/Fingerprint.cmake) for the sequence cache keys; recomputed
# whenever a generator source changes (the glob is re-checked at build time).
file(GLOB_RECURSE ABSLAM_GENERATOR_INPUTS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/sim/* ${PROJECT_SOURCE_DIR}/scenes/*)
set(ABSLAM_FINGERPRINT_H ${CMAKE_CURRENT_BINARY_DIR}/generated/generator_fingerprint.h)
add_custom_command(OUTPUT ${ABSLAM_FINGERPRINT_H}
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${ABSLAM_FINGERPRINT_H}
          -P ${PROJECT_SOURCE_DIR}/cmake/Fingerprint.cmake
  DEPENDS ${ABSLAM_GENERATOR_INPUTS} ${PROJECT_SOURCE_DIR}/tools/abslam/cmd_generate.cc
          ${PROJECT_SOURCE_DIR}/cmake/WriteIfChanged.cmake
          ${PROJECT_SOURCE_DIR}/tools/abslam/cmd_shake.cc ${PROJECT_SOURCE_DIR}/cmake/Fingerprint.cmake
  COMMENT "Generator fingerprint for the suite's cache keys" VERBATIM)
target_sources(abslam_suite PRIVATE ${ABSLAM_FINGERPRINT_H})
target_include_directories(abslam_suite PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The commit the binary is built from (cmake/BuildCommit.cmake), for the reports' commit line.
# The target runs at every build; the header changes, and its users rebuild, only when the
# commit or the tree's dirty state does.
set(ABSLAM_BUILD_COMMIT_H ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.h)
add_custom_target(abslam_build_commit
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${ABSLAM_BUILD_COMMIT_H}
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildCommit.cmake
  BYPRODUCTS ${ABSLAM_BUILD_COMMIT_H}
  COMMENT "Commit of the build for the reports" VERBATIM)
add_dependencies(abslam_suite abslam_build_commit)
