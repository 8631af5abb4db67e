# Google Benchmark programs; timings live here, never in pass/fail tests.
file(GLOB ABSLAM_BENCH_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file ${ABSLAM_BENCH_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  add_subdirectory(${rel})
endforeach()
