abslam_test(NAME test_slam_kitti SOURCES kitti_run_test.cc DEPS slam_system slam_eval LABELS scenario)
# Generate 10 s sequences (a few seconds each at the generator's measured speed) and run them.
abslam_test(NAME test_slam_scenarios SOURCES scenario_run_test.cc DEPS slam_system slam_eval LABELS scenario)
abslam_test(NAME test_slam_ab_vs_orb SOURCES ab_vs_orb_test.cc DEPS slam_system slam_eval LABELS scenario)
abslam_test(NAME test_slam_faults SOURCES fault_test.cc DEPS slam_system opencv_imgcodecs LABELS scenario)
abslam_test(NAME test_slam_shaken_kitti SOURCES shaken_kitti_test.cc DEPS slam_system slam_eval sim_shake LABELS scenario)
# The sha256 of TRAJ.txt / STATS.csv of a 4 s generated run and a KITTI slice, both modes.
abslam_test(NAME test_slam_pinned_bytes SOURCES pinned_bytes_test.cc DEPS slam_system sim_writer LABELS scenario)
# The settings registry: strict namespaces, ranges, docs/settings.md up to date.
abslam_test(NAME test_slam_settings_keys SOURCES settings_keys_test.cc DEPS slam_system LABELS unit)
# The KITTI clip played twice: the camera kidnapped 90 m back to the start, found again.
abslam_test(NAME test_slam_kidnapped_kitti SOURCES kidnapped_kitti_test.cc DEPS slam_system slam_eval LABELS scenario)
# town-loop with a 1.5 s blackout halfway round: lost, a second map, merged at the lap's end.
abslam_test(NAME test_slam_blackout SOURCES blackout_test.cc DEPS slam_system slam_eval opencv_imgcodecs LABELS scenario)
# The deterministic runner's model of a busy mapper.
abslam_test(NAME test_slam_mapping_cost_model SOURCES mapping_cost_model_test.cc DEPS slam_system LABELS unit)
# The KITTI clip's accuracy level in both modes (long: the full clip twice).
abslam_test(NAME test_slam_kitti_accuracy SOURCES kitti_accuracy_test.cc DEPS slam_system slam_eval LABELS full)
