add_executable(bench_flow flow_bench.cc)
target_compile_options(bench_flow PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(bench_flow PRIVATE slam_match slam_solve slam_optimize benchmark::benchmark)
