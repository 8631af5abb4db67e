# abslam run links the SLAM system (slam_system).
target_link_libraries(abslam PRIVATE slam_system)
