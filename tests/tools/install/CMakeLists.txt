# cmake --install into a temporary prefix; the installed abslam generates outside the source tree.
add_test(NAME install_generate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(install_generate PROPERTIES LABELS scenario TIMEOUT 600)
