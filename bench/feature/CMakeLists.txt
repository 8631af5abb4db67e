add_executable(bench_feature orb_extractor_bench.cc)
target_compile_options(bench_feature PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(bench_feature PRIVATE slam_feature opencv_imgcodecs benchmark::benchmark)
target_compile_definitions(bench_feature PRIVATE ABSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
