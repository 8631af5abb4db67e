# abslam_plot: small cairo plotting library (plot.h). abslam_eval_plot: the trajectory figure
# of `abslam eval --plot`, reusable by suite reports.
add_library(abslam_plot STATIC plot.cc)
target_include_directories(abslam_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(abslam_plot PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(abslam_plot PUBLIC PkgConfig::CAIRO slam_util)

add_library(abslam_eval_plot STATIC eval_plot.cc)
target_include_directories(abslam_eval_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(abslam_eval_plot PRIVATE ${ABSLAM_WARNINGS})
target_link_libraries(abslam_eval_plot PUBLIC abslam_plot slam_eval)
