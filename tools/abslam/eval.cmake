# abslam eval: evaluation library, plotting library (tools/plot) and the trajectory figure.
target_link_libraries(abslam PRIVATE slam_eval abslam_plot abslam_eval_plot)
