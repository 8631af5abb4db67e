# Tests mirror the modules: tests/<area>/<module>/CMakeLists.txt registers GoogleTest suites.
# Labels: unit (fast, default), scenario (short rendered runs), full (long; not in the default run).
# The real footage some tests read (tests/common/real_data.h); the ABSLAM_REAL_DATA environment
# variable overrides it when the tests run. Tests that read it skip when it is absent.
set(ABSLAM_REAL_DATA "${PROJECT_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "folder holding the real KITTI clip kitti-07-first160 used by some tests")
add_compile_definitions(ABSLAM_REAL_DATA_DIR="${ABSLAM_REAL_DATA}")
file(GLOB_RECURSE ABSLAM_TEST_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT ABSLAM_TEST_LISTS)
foreach(list_file ${ABSLAM_TEST_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  add_subdirectory(${rel})
endforeach()
