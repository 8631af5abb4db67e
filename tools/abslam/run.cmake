# abslam run links the SLAM system (slamcore).
target_link_libraries(abslam PRIVATE slam_system)
