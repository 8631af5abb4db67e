# The demo's table step (tools/demo-table.sh) on a short rendered sequence.
add_test(NAME demo_table
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/demo_table_test.sh $<TARGET_FILE:abslam> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(demo_table PROPERTIES LABELS scenario TIMEOUT 600)
