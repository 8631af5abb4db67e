abslam_test(NAME test_loop_solvers SOURCES sim3_solver_test.cc essential_graph_test.cc
                                          path_distance_test.cc
            DEPS slam_loop LABELS unit)
# Map merging on two maps the tracker builds from the synthetic world.
abslam_test(NAME test_loop_merge SOURCES merge_test.cc DEPS slam_loop slam_tracking slam_mapping
            LABELS unit COST 25)
# The drift bound on a loop's correction, on a route whose start stands again further on.
abslam_test(NAME test_loop_look_alike SOURCES look_alike_test.cc
            DEPS slam_loop slam_tracking slam_mapping LABELS unit COST 35)
# The copied-out bundle adjustment and its write-back.
abslam_test(NAME test_loop_map_bundle SOURCES map_bundle_test.cc
            DEPS slam_loop slam_tracking slam_mapping LABELS unit COST 5)
