add_executable(bench_place place_bench.cc)
target_compile_options(bench_place PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(bench_place PRIVATE slam_place benchmark::benchmark benchmark::benchmark_main)
