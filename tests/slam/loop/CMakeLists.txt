abslam_test(NAME test_loop_solvers SOURCES sim3_solver_test.cc essential_graph_test.cc
            DEPS slam_loop LABELS unit)
