# Tests mirror the modules: tests/<area>/<module>/CMakeLists.txt registers GoogleTest suites.
# Labels: unit (fast, default), scenario (short rendered runs), full (long; not in the default run).
file(GLOB_RECURSE ABSLAM_TEST_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT ABSLAM_TEST_LISTS)
foreach(list_file ${ABSLAM_TEST_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  add_subdirectory(${rel})
endforeach()
