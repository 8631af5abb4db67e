abslam_test(NAME test_slam_kitti SOURCES kitti_run_test.cc DEPS slam_system slam_eval LABELS scenario)
# Generates two 10 s sequences (rendering ~1-5 min each on this machine): label full, not in the default run.
abslam_test(NAME test_slam_scenarios SOURCES scenario_run_test.cc DEPS slam_system slam_eval LABELS full)
abslam_test(NAME test_slam_faults SOURCES fault_test.cc DEPS slam_system opencv_imgcodecs LABELS scenario)
