add_executable(bench_optimize optimize_bench.cc)
target_compile_options(bench_optimize PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(bench_optimize PRIVATE slam_optimize benchmark::benchmark)
