abslam_test(NAME test_place_index SOURCES place_index_test.cc DEPS slam_place LABELS unit)
abslam_test(NAME test_place_rendered SOURCES place_rendered_test.cc
            DEPS slam_place slam_feature sim_render LABELS scenario)
