// Helpers for the slam/io tests: a fresh temporary folder per test and file writers.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace abslam::testing_io {

namespace fs = std::filesystem;

// One folder per test process, /tmp/abslam-io-<pid>/, removed when the process exits (also
// after a failed assertion); a crashed process leaves it, and the next run of the same pid
// starts it afresh.
inline const fs::path& ProcessDir() {
  struct Owner {
    fs::path dir;
    Owner() : dir(fs::temp_directory_path() / ("abslam-io-" + std::to_string(::getpid()))) {
      fs::remove_all(dir);
      fs::create_directories(dir);
    }
    ~Owner() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  };
  static const Owner owner;
  return owner.dir;
}

inline fs::path FreshDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = ProcessDir() / (std::string(info->name()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline void WritePng(const fs::path& path, int width, int height, int value = 100) {
  fs::create_directories(path.parent_path());
  cv::imwrite(path.string(), cv::Mat(height, width, CV_8UC1, cv::Scalar(value)));
}

// The InputError message of `fn`, or "" when it does not throw one.
template <typename Fn>
std::string ErrorOf(Fn fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace abslam::testing_io
