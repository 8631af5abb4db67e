add_executable(bench_slam tracking_bench.cc)
target_compile_options(bench_slam PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(bench_slam PRIVATE slam_system benchmark::benchmark)
target_compile_definitions(bench_slam PRIVATE ABSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
