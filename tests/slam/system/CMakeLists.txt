abslam_test(NAME test_slam_kitti SOURCES kitti_run_test.cc DEPS slam_system slam_eval LABELS scenario COST 18)
# Generate 10 s sequences (a few seconds each at the generator's measured speed) and run them.
abslam_test(NAME test_slam_scenarios SOURCES scenario_run_test.cc DEPS slam_system slam_eval LABELS scenario COST 12)
abslam_test(NAME test_slam_ab_vs_orb SOURCES ab_vs_orb_test.cc DEPS slam_system slam_eval LABELS scenario COST 12)
abslam_test(NAME test_slam_faults SOURCES fault_test.cc DEPS slam_system opencv_imgcodecs LABELS scenario)
abslam_test(NAME test_slam_shaken_kitti SOURCES shaken_kitti_test.cc DEPS slam_system slam_eval sim_shake LABELS scenario COST 15)
# The sha256 of TRAJ.txt / STATS.csv of a 4 s generated run and a KITTI slice, both modes.
abslam_test(NAME test_slam_pinned_bytes SOURCES pinned_bytes_test.cc DEPS slam_system sim_writer LABELS scenario)
# The settings registry: strict namespaces, ranges, docs/settings.md up to date.
abslam_test(NAME test_slam_settings_keys SOURCES settings_keys_test.cc DEPS slam_system LABELS unit)
# The KITTI clip played twice: the camera kidnapped 90 m back to the start, found again.
abslam_test(NAME test_slam_kidnapped_kitti SOURCES kidnapped_kitti_test.cc DEPS slam_system slam_eval LABELS scenario
            COST 17)
# town-loop with a 1.5 s blackout halfway round: lost, a second map, merged at the lap's end.
# One process, so that both modes run on one generated sequence.
abslam_test(NAME test_slam_blackout SOURCES blackout_test.cc DEPS slam_system slam_eval opencv_imgcodecs
            LABELS scenario COST 100 ONE_PROCESS)
# Relocalisation over the atlas: the camera, lost in a second map, is carried to a place only
# the first map knows and continues in it.
abslam_test(NAME test_slam_atlas_relocalisation SOURCES atlas_relocalisation_test.cc
            DEPS slam_system slam_eval opencv_imgcodecs LABELS scenario COST 30)
# The threaded runner's next-frame extraction on the KITTI clip tracks as extraction in place.
abslam_test(NAME test_slam_extraction_ahead SOURCES extraction_ahead_run_test.cc DEPS slam_system LABELS unit)
# The deterministic runner's model of a busy mapper.
abslam_test(NAME test_slam_mapping_cost_model SOURCES mapping_cost_model_test.cc DEPS slam_system LABELS unit)
# The KITTI clip's accuracy level in both modes (long: fourteen runs of the clip, about 4 min).
abslam_test(NAME test_slam_kitti_accuracy SOURCES kitti_accuracy_test.cc DEPS slam_system slam_eval LABELS full)
