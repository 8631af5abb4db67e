// A sequence folder built from the KITTI clip in the temporary directory for the tests of one
// suite (built once, removed at the end), and the clip's text files read line by line.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests/common/real_data.h"

namespace abslam::testing {

// The lines of a text file that are neither empty nor comments.
inline std::vector<std::string> DataLines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') out.push_back(line);
  }
  return out;
}

// build(clip, dir) writes the folder and returns a figure the tests need (a timestamp); nothing
// is built without the clip.
class ClipSequence {
 public:
  using Builder =
      std::function<double(const std::filesystem::path& clip, const std::filesystem::path& dir)>;
  ClipSequence(const std::string& name, const Builder& build)
      : dir_(std::filesystem::temp_directory_path() /
             ("abslam-" + name + "-" + std::to_string(::getpid()))) {
    if (testing_data::HaveKittiClip()) value_ = build(testing_data::KittiClip(), dir_);
  }
  ~ClipSequence() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ClipSequence(const ClipSequence&) = delete;
  ClipSequence& operator=(const ClipSequence&) = delete;
  const std::filesystem::path& dir() const { return dir_; }
  double value() const { return value_; }

 private:
  std::filesystem::path dir_;
  double value_ = 0;
};

}  // namespace abslam::testing
