#include "slam/feature/extraction_ahead.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace abslam {
namespace {

cv::Mat Noise(unsigned seed) {
  cv::Mat noise(240, 320, CV_8UC1), out;
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, out, cv::Size(0, 0), 1.5);
  return out;
}

bool SameExtraction(const std::vector<cv::KeyPoint>& a, const cv::Mat& da,
                    const std::vector<cv::KeyPoint>& b, const cv::Mat& db) {
  if (a.size() != b.size() || da.size() != db.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].pt != b[i].pt || a[i].angle != b[i].angle || a[i].octave != b[i].octave ||
        a[i].response != b[i].response) {
      return false;
    }
  }
  return cv::countNonZero(da != db) == 0;
}

TEST(ExtractionAhead, GivesTheBytesOfAnExtractionInPlace) {
  const cv::Mat image = Noise(1);
  OrbExtractor in_place(OrbExtractorOptions{}), ahead_extractor(OrbExtractorOptions{});
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  in_place.Extract(image, &kps, &desc);
  ASSERT_GT(kps.size(), 200u);
  ExtractionAhead ahead;
  ahead.Start(&ahead_extractor, image, 42);
  EXPECT_TRUE(ahead.Pending());
  const std::optional<ExtractionAhead::Result> r = ahead.Take(&ahead_extractor, 42);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(ahead.Pending());
  EXPECT_TRUE(SameExtraction(kps, desc, r->keypoints, r->descriptors));
  EXPECT_GT(r->cpu_ms, 0.0);
  EXPECT_GE(r->wall_ms, 0.0);
}

TEST(ExtractionAhead, GivesNothingForAnotherFrameOrExtractor) {
  const cv::Mat image = Noise(2);
  OrbExtractor a(OrbExtractorOptions{}), b(OrbExtractorOptions{});
  ExtractionAhead ahead;
  EXPECT_FALSE(ahead.Take(&a, 1).has_value());  // nothing started
  ahead.Start(&a, image, 1);
  EXPECT_FALSE(ahead.Take(&a, 2).has_value());
  EXPECT_FALSE(ahead.Pending());  // dropped
  ahead.Start(&a, image, 1);
  EXPECT_FALSE(ahead.Take(&b, 1).has_value());
  EXPECT_FALSE(ahead.Take(&a, 1).has_value());  // already dropped by the mismatch
}

TEST(ExtractionAhead, ANewStartReplacesTheOneNotTaken) {
  const cv::Mat first = Noise(3), second = Noise(4);
  OrbExtractor extractor(OrbExtractorOptions{}), reference(OrbExtractorOptions{});
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  reference.Extract(second, &kps, &desc);
  ExtractionAhead ahead;
  ahead.Start(&extractor, first, 10);
  ahead.Start(&extractor, second, 11);
  EXPECT_FALSE(ahead.Take(&extractor, 10).has_value());
  ahead.Start(&extractor, first, 10);
  ahead.Start(&extractor, second, 11);
  const std::optional<ExtractionAhead::Result> r = ahead.Take(&extractor, 11);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(SameExtraction(kps, desc, r->keypoints, r->descriptors));
}

}  // namespace
}  // namespace abslam
