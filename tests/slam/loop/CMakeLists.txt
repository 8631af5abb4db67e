abslam_test(NAME test_loop_solvers SOURCES sim3_solver_test.cc essential_graph_test.cc
            DEPS slam_loop LABELS unit)
# Map merging on two maps the tracker builds from the synthetic world.
abslam_test(NAME test_loop_merge SOURCES merge_test.cc DEPS slam_loop slam_tracking slam_mapping
            LABELS unit)
