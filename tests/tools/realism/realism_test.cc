// Realism statistics on synthetic frames with a known noise level and a known vignetting.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "tests/common/real_data.h"
#include "tools/realism/realism.h"

namespace abslam::realism {
namespace {

namespace fs = std::filesystem;

// A smooth random texture zoomed in and drifting right and outwards, times a vignetting of
// 1 + v r^2, plus white noise of sigma grey levels.
fs::path MakeFrames(const std::string& name, double sigma, double v, int frames = 12) {
  const fs::path dir = fs::temp_directory_path() / ("abslam-realism-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::mt19937 rng(7);
  cv::Mat base(300, 400, CV_32F);
  cv::randu(base, 0.0f, 1.0f);
  cv::GaussianBlur(base, base, cv::Size(), 4.0);
  cv::normalize(base, base, 40, 200, cv::NORM_MINMAX);
  std::normal_distribution<float> noise(0.0f, float(sigma));
  for (int k = 0; k < frames; ++k) {
    const double zoom = 1.0 + 0.02 * k;
    cv::Mat warp =
        (cv::Mat_<double>(2, 3) << zoom, 0, 2.0 * k - (zoom - 1) * 200, 0, zoom, -(zoom - 1) * 150);
    cv::Mat f;
    cv::warpAffine(base, f, warp, cv::Size(320, 240), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    cv::Mat img(240, 320, CV_8U);
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x) {
        const double r2 = ((x - 159.5) * (x - 159.5) + (y - 119.5) * (y - 119.5)) /
                          (160.0 * 160.0 + 120.0 * 120.0);
        img.at<uint8_t>(y, x) =
            cv::saturate_cast<uint8_t>(f.at<float>(y, x) * (1 + v * r2) + noise(rng));
      }
    char file[32];
    std::snprintf(file, sizeof file, "%06d.png", k);
    cv::imwrite((dir / file).string(), img);
  }
  return dir;
}

double MedianNoise(const ImageStats& s) {
  std::vector<double> v;
  for (size_t b = 0; b < s.noise_sigma.size(); ++b)
    if (s.noise_patches[b] >= 30) v.push_back(s.noise_sigma[b]);
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

TEST(Realism, NoiseFromFlatPatchesScalesWithTheNoise) {
  const ImageStats a = ComputeStats(ListImages(MakeFrames("n2", 2.0, 0.0)), RealismOptions{});
  const ImageStats b = ComputeStats(ListImages(MakeFrames("n4", 4.0, 0.0)), RealismOptions{});
  EXPECT_GT(MedianNoise(a), 0.75 * 2.0);
  EXPECT_LT(MedianNoise(a), 1.1 * 2.0);
  EXPECT_NEAR(MedianNoise(b) / MedianNoise(a), 2.0, 0.2);
}

TEST(Realism, FalloffFromTrackedPointsFindsTheVignetting) {
  const ImageStats flat = ComputeStats(ListImages(MakeFrames("v0", 1.0, 0.0)), RealismOptions{});
  const ImageStats vig = ComputeStats(ListImages(MakeFrames("v2", 1.0, -0.25)), RealismOptions{});
  EXPECT_NEAR(flat.corner_falloff, 1.0, 0.04);
  // The fit is attenuated (tracking and patch sampling errors): a quarter of the true falloff
  // of 0.25 is lost on these frames. Both sequences of a comparison go through the same fit.
  EXPECT_GT(vig.corner_falloff, 0.72);
  EXPECT_LT(vig.corner_falloff, 0.86);
  EXPECT_GT(vig.klt_survival, 0.8);
  // The comparison flags the difference of 0.25 at the corners and passes a sequence against
  // itself.
  bool corner_fails = false;
  for (const Check& c : Compare(vig, flat))
    if (c.statistic == "corner_falloff") corner_fails = !c.pass;
  EXPECT_TRUE(corner_fails);
  for (const Check& c : Compare(vig, vig)) EXPECT_TRUE(c.pass) << c.statistic;
}

TEST(Realism, ReadsTheKittiClip) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const ImageList list = ListImages(testing_data::KittiClip());
  EXPECT_EQ(list.layout, "kitti");
  EXPECT_EQ(list.files.size(), 160u);
  ASSERT_EQ(list.times_s.size(), 160u);
  EXPECT_NEAR(MedianFrameInterval(list), 0.1036, 0.002);
}

}  // namespace
}  // namespace abslam::realism
