# The include-direction check of docs/architecture.md, run as a test so that CI enforces it.
add_test(NAME layering.includes COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check-includes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering.includes PROPERTIES LABELS unit)
