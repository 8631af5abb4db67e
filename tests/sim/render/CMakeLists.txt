abslam_test(NAME test_render_projection SOURCES projection_test.cc DEPS sim_render LABELS unit)
abslam_test(NAME test_render_appearance SOURCES appearance_test.cc DEPS sim_render ${OpenCV_LIBS}
            LABELS scenario)
abslam_test(NAME test_render_rolling_shutter SOURCES rolling_shutter_test.cc DEPS sim_render
            LABELS unit)
abslam_test(NAME test_render_closed_surfaces SOURCES closed_surfaces_test.cc DEPS sim_render
            LABELS unit)
abslam_test(NAME test_render_pipeline SOURCES pipeline_test.cc DEPS sim_render ${OpenCV_LIBS}
            LABELS unit)
abslam_test(NAME test_render_road_lod SOURCES road_lod_test.cc DEPS sim_render LABELS unit)
abslam_test(NAME test_render_process SOURCES render_process_test.cc DEPS sim_render ${OpenCV_LIBS}
            LABELS unit)
abslam_test(NAME test_render_street_scene SOURCES street_scene_test.cc DEPS sim_render LABELS unit)
