// Where the tests find the real footage: the KITTI odometry clip kitti-07-first160 (160 frames of
// sequence 07 with ground truth, KITTI layout; docs/formats.md#sequence-folder). The data is not
// part of the repository. Its folder is, in this order: the ABSLAM_REAL_DATA environment
// variable, then the CMake cache variable ABSLAM_REAL_DATA (default: ../shared/data/real beside
// the source tree). A test that reads the clip skips when it is absent, with one line that says
// where to put it; tools/test.sh counts those lines.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#ifndef ABSLAM_REAL_DATA_DIR
#define ABSLAM_REAL_DATA_DIR ABSLAM_SOURCE_DIR "/../shared/data/real"
#endif

namespace abslam::testing_data {

// The folder holding the real clips.
inline std::filesystem::path RealDataDir() {
  const char* env = std::getenv("ABSLAM_REAL_DATA");
  return std::filesystem::path(env && *env ? env : ABSLAM_REAL_DATA_DIR);
}

inline std::filesystem::path KittiClip() { return RealDataDir() / "kitti-07-first160"; }

inline bool HaveKittiClip() {
  std::error_code ec;
  return std::filesystem::is_regular_file(KittiClip() / "times.txt", ec) &&
         std::filesystem::is_directory(KittiClip() / "image_0", ec);
}

// The skip line. It starts with "real data:" (tools/test.sh counts the tests that print it).
inline std::string KittiClipMissing() {
  return "real data: no KITTI clip at " + KittiClip().string() +
         "; put the folder kitti-07-first160 (image_0/, times.txt, calib.txt, groundtruth.txt) "
         "under a folder DIR and set ABSLAM_REAL_DATA=DIR (or configure with "
         "-DABSLAM_REAL_DATA=DIR)";
}

}  // namespace abslam::testing_data

// Skips the current test (or, in SetUpTestSuite, the whole suite) when the clip is absent.
#define ABSLAM_SKIP_WITHOUT_KITTI_CLIP()                          \
  do {                                                            \
    if (!::abslam::testing_data::HaveKittiClip())                 \
      GTEST_SKIP() << ::abslam::testing_data::KittiClipMissing(); \
  } while (0)
