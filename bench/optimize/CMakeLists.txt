add_executable(bench_optimize optimize_bench.cc)
target_compile_options(bench_optimize PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(bench_optimize PRIVATE slam_optimize benchmark::benchmark)

add_executable(bench_solve solve_bench.cc)
target_compile_options(bench_solve PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(bench_solve PRIVATE slam_solve benchmark::benchmark benchmark::benchmark_main)
