add_executable(bench_flow flow_bench.cc)
target_link_libraries(bench_flow PRIVATE slam_match benchmark::benchmark)
