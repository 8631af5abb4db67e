# The robustness sweeps (label `full`): the shaken KITTI clip over five vibration seeds and the
# rendered bumpy drives over three generator seeds, through the real `abslam stress`, each
# asserting how often AB succeeds (completion >= 0.95 and ATE <= 1 % of the path).
add_test(NAME sweep_shaken_kitti
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweeps.sh $<TARGET_FILE:abslam> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR} kitti ${ABSLAM_REAL_DATA}/kitti-07-first160)
set_tests_properties(sweep_shaken_kitti PROPERTIES LABELS full SKIP_RETURN_CODE 77 TIMEOUT 3600)
add_test(NAME sweep_rendered_bumps
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweeps.sh $<TARGET_FILE:abslam> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR} rendered)
set_tests_properties(sweep_rendered_bumps PROPERTIES LABELS full SKIP_RETURN_CODE 77 TIMEOUT 7200)
