cmake_minimum_required(VERSION 3.20)
project(abslam VERSION 0.1.0 LANGUAGES C CXX)

# ORB-SLAM3AB: monocular ORB SLAM with optical-flow inter-frame matching, plus a
# bumpy-road simulator and an evaluation harness. Modules and layering: docs/architecture.md.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ABSLAM_WERROR "Treat warnings as errors" OFF)
option(ABSLAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ABSLAM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ABSLAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ABSLAM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

set(ABSLAM_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(ABSLAM_WERROR)
  list(APPEND ABSLAM_WARNINGS -Werror)
endif()
if(ABSLAM_SANITIZE)
  # UndefinedBehaviorSanitizer without the checks that ASan already covers (object-size: reads
  # past an object) or that this code has no use for (vptr: dynamic-type checks of polymorphic
  # casts; function: calls through mistyped function pointers; pointer-overflow: wrapping
  # pointer arithmetic). Together they make about a fifth of the sanitizer build's compile time.
  set(ABSLAM_UBSAN_OFF vptr,object-size,pointer-overflow)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    string(APPEND ABSLAM_UBSAN_OFF ",function")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=${ABSLAM_UBSAN_OFF}
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=${ABSLAM_UBSAN_OFF})
endif()
# lld links the ~60 executables several times faster than the default linker when installed.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=lld" ABSLAM_HAVE_LLD)
if(ABSLAM_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()
# Determinism: no -ffast-math, no FMA contraction across builds (docs/architecture.md#determinism).
add_compile_options(-ffp-contract=off)

find_package(PkgConfig REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d video calib3d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(Bullet REQUIRED)
find_package(assimp REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

include(cmake/AbslamModule.cmake)

add_subdirectory(slam)
add_subdirectory(sim)
add_subdirectory(tools)
include(cmake/Package.cmake)

if(ABSLAM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ABSLAM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(ABSLAM_FUZZ)
  add_subdirectory(fuzz)
endif()
