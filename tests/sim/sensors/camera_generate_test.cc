// Rendered `abslam generate` with the camera model: every stage on gives the same bytes twice,
// writes its files, and the sequence reader hands the lens coefficients of calib.yaml to the
// SLAM's camera.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "slam/feature/preprocess.h"
#include "slam/io/sequence.h"
#include "tests/common/abslam_shell.h"

namespace {
namespace fs = std::filesystem;

using abslam::testing_shell::Slurp;

int Abslam(const std::string& args) { return abslam::testing_shell::RunAbslam(args).code; }

class CameraGenerate : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("abslam-camera-generate-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(CameraGenerate, EveryStageOnIsDeterministicAndWritesItsFiles) {
  const fs::path scenario = root_ / "s.yaml";
  std::ofstream(scenario) << "name: all-stages\nduration_s: 0.4\n"
                             "camera: {preset: dashcam, width: 320, height: 180,\n"
                             "  photometric: {camera_seed: 3}, jpeg_quality: 80}\n";
  ASSERT_EQ(Abslam("generate " + scenario.string() + " -o " + (root_ / "a").string() + " --quiet"),
            0);
  ASSERT_EQ(Abslam("generate " + scenario.string() + " -o " + (root_ / "b").string() + " --quiet"),
            0);
  EXPECT_EQ(Slurp(root_ / "a/manifest.json"), Slurp(root_ / "b/manifest.json"));
  for (const char* f : {"mav0/cam0/exposure.csv", "times.txt", "pcalib.txt", "vignette.png"})
    EXPECT_TRUE(fs::exists(root_ / "a" / f)) << f;
  const std::string calib = Slurp(root_ / "a/calib.yaml");
  EXPECT_NE(calib.find("Camera1.k1: -0.3"), std::string::npos);
  EXPECT_NE(Slurp(root_ / "a/mav0/cam0/sensor.yaml").find("[-0.3, 0.09,"), std::string::npos);
  const abslam::Sequence seq = abslam::OpenSequence(root_ / "a");
  EXPECT_EQ(seq.layout, "euroc");
  EXPECT_DOUBLE_EQ(seq.camera.dist[0], -0.3);
  EXPECT_DOUBLE_EQ(seq.camera.dist[1], 0.09);
  // The dashcam is colour: BGR frames whose channels differ (their own noise), which the SLAM's
  // reader converts to grey.
  ASSERT_GE(seq.frames.size(), 10u);
  const std::optional<cv::Mat> image = abslam::LoadImage(seq.frames[5]);
  ASSERT_TRUE(image.has_value());
  ASSERT_EQ(image->type(), CV_8UC3);
  std::vector<cv::Mat> bgr;
  cv::split(*image, bgr);
  EXPECT_GT(cv::norm(bgr[0], bgr[1], cv::NORM_L1) / double(image->total()), 0.5);
  EXPECT_GT(cv::mean(*image)[0], 10.0);
  const cv::Mat grey = abslam::ToGrey(*image, seq.rgb);
  EXPECT_EQ(grey.type(), CV_8UC1);
  EXPECT_EQ(grey.size(), image->size());
}

}  // namespace
