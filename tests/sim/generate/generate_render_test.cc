// Rendered `abslam generate` runs: two generations give identical manifest hashes (images
// included), the images are real renders (not flat), and the sequence reads back through slam/io.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

#include "slam/io/sequence.h"
#include "tests/common/abslam_shell.h"

namespace {
namespace fs = std::filesystem;

using abslam::testing_shell::Slurp;

int Generate(const std::string& args) {
  return abslam::testing_shell::RunAbslam("generate " + args + " --quiet").code;
}

TEST(GenerateRendered, DeterministicAndReadable) {
  const fs::path root =
      fs::temp_directory_path() / ("abslam-generate-render-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path scenario = root / "s.yaml";
  std::ofstream(scenario)
      << "name: rendered\nduration_s: 0.4\ncamera: {width: 320, height: 240, exposure_ms: 4}\n"
         "road: {route: [[0, 0], [80, 0]], bumps: [{at_m: 2, height_m: 0.1, length_m: 0.5}]}\n"
         "shake: {mount_vibration: {amplitude_deg: 0.2, freq_hz: 12}}\n";
  ASSERT_EQ(Generate(scenario.string() + " -o " + (root / "a").string() + " --depth"), 0);
  ASSERT_EQ(Generate(scenario.string() + " -o " + (root / "b").string() + " --depth"), 0);
  const std::string a = Slurp(root / "a/manifest.json");
  EXPECT_NE(a.find("mav0/depth0/data/"), std::string::npos);
  EXPECT_EQ(a, Slurp(root / "b/manifest.json"));

  const abslam::Sequence seq = abslam::OpenSequence(root / "a");
  ASSERT_EQ(seq.frames.size(), 13u);
  const auto img = abslam::LoadImage(seq.frames[6]);
  ASSERT_TRUE(img.has_value());
  EXPECT_EQ(img->cols, 320);
  cv::Scalar mean, stddev;
  cv::meanStdDev(*img, mean, stddev);
  EXPECT_GT(stddev[0], 10.0);  // textured road, sky and scene, not a flat placeholder
  fs::remove_all(root);
}

}  // namespace
