// Helpers shared by the suite's unit tests: a fresh temporary folder per test, and the message of
// the InputError a call throws.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "slam/util/error.h"

namespace abslam::suite::testing_support {

// An empty folder under the system's temporary one, named by `prefix`, the process, `tag` and
// the running test.
inline std::filesystem::path TempRoot(const std::string& prefix, const std::string& tag = "") {
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() /
      (prefix + "-" + std::to_string(::getpid()) + "-" + (tag.empty() ? "" : tag + "-") +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  return root;
}

// The message of the InputError `f` throws, or "(no error)".
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace abslam::suite::testing_support
