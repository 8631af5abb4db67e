# abslam_module(NAME <target> [SOURCES ...] [DEPS ...])
# One static library per module folder. A module links only what it may include
# (docs/architecture.md); tools/check-includes.sh checks the #include lines too.
function(abslam_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  if(M_SOURCES)
    add_library(${M_NAME} STATIC ${M_SOURCES})
    target_include_directories(${M_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
    target_compile_options(${M_NAME} PRIVATE ${ABSLAM_WARNINGS})
    target_link_libraries(${M_NAME} PUBLIC ${M_DEPS})
  else()
    add_library(${M_NAME} INTERFACE)
    target_include_directories(${M_NAME} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${M_NAME} INTERFACE ${M_DEPS})
  endif()
endfunction()

# abslam_test(NAME <test> SOURCES ... DEPS ... [LABELS ...] [COST <seconds>] [ONE_PROCESS])
# COST is a rough run time in seconds: CTest starts the costliest tests first, so that a long
# test does not start last and leave one core idle at the end (a fresh clone has no timing
# history for CTest to order by). ONE_PROCESS registers the executable as one CTest test
# instead of one per GoogleTest case, for suites whose SetUpTestSuite builds an input that all
# cases share (a generated sequence), so that it is built once.
function(abslam_test)
  cmake_parse_arguments(T "ONE_PROCESS" "NAME;COST" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_compile_options(${T_NAME} PRIVATE ${ABSLAM_WARNINGS})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  # Tests include their shared helpers by path from the root (tests/common/...).
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${T_NAME} PRIVATE
    ABSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ABSLAM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  if(T_ONE_PROCESS)
    add_test(NAME ${T_NAME} COMMAND ${T_NAME})
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" COST ${T_COST})
  else()
    gtest_discover_tests(${T_NAME} PROPERTIES LABELS "${T_LABELS}" COST ${T_COST}
                         DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
