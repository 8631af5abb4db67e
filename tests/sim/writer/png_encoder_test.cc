// The own PNG encoder: lossless round trip through OpenCV's (libpng's) decoder for every
// supported type and filter, byte-identical output for identical input, and real compression.
#include "sim/writer/png_encoder.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

namespace abslam::sim {
namespace {

// A noisy gradient, like a rendered frame: smooth structure plus sensor noise.
cv::Mat NoisyGradient(int w, int h, int type, uint32_t seed) {
  cv::Mat img(h, w, type);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  const double scale = img.depth() == CV_16U ? 257.0 : 1.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < img.channels(); ++c) {
        const double v = 40.0 + 150.0 * x / w + 30.0 * c + noise(rng);
        const double q = std::clamp(v * scale, 0.0, scale * 255.0);
        if (img.depth() == CV_16U) {
          img.ptr<uint16_t>(y)[x] = uint16_t(q);
        } else {
          img.ptr<uint8_t>(y)[x * img.channels() + c] = uint8_t(q);
        }
      }
    }
  }
  return img;
}

void ExpectRoundTrip(const cv::Mat& img, const PngOptions& options) {
  const std::vector<uint8_t> png = EncodePng(img, options);
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty()) << "libpng could not decode " << img.size() << " type " << img.type();
  ASSERT_EQ(back.type(), img.type());
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0)
      << "filter " << int(options.filter) << " size " << img.size() << " type " << img.type();
}

TEST(PngEncoder, LosslessForEveryTypeAndFilter) {
  for (int f = 0; f <= 4; ++f) {
    PngOptions o;
    o.filter = static_cast<PngFilter>(f);
    o.rows_per_block = 7;  // several blocks, the last one short
    for (int type : {CV_8UC1, CV_8UC3, CV_16UC1}) {
      ExpectRoundTrip(NoisyGradient(64, 45, type, 3u + f), o);
      cv::Mat random(33, 17, type);
      cv::randu(random, 0, type == CV_16UC1 ? 65536 : 256);  // incompressible
      ExpectRoundTrip(random, o);
      ExpectRoundTrip(cv::Mat(9, 13, type, cv::Scalar::all(5)), o);  // two symbols only
      ExpectRoundTrip(cv::Mat(1, 1, type, cv::Scalar::all(200)), o);
    }
  }
}

TEST(PngEncoder, SkewedStatisticsNeedLengthLimitedCodes) {
  // Fibonacci-like symbol counts force a Huffman tree deeper than 15 bits before limiting.
  std::vector<uint8_t> values;
  uint64_t a = 1, b = 1;
  for (int s = 0; s < 24; ++s) {
    for (uint64_t k = 0; k < a; ++k) values.push_back(uint8_t(s * 10));
    const uint64_t c = a + b;
    a = b;
    b = c;
  }
  cv::Mat img(1, static_cast<int>(values.size()), CV_8UC1, values.data());
  PngOptions o;
  o.filter = PngFilter::kNone;
  o.rows_per_block = 1;
  ExpectRoundTrip(img.clone(), o);
}

TEST(PngEncoder, DeterministicAndCompresses) {
  const cv::Mat img = NoisyGradient(640, 480, CV_8UC1, 11u);
  const std::vector<uint8_t> a = EncodePng(img), b = EncodePng(img.clone());
  EXPECT_EQ(a, b);
  EXPECT_LT(a.size(), img.total() * 6 / 10);  // noise of sigma 2: about 3.5 bits per pixel
  ExpectRoundTrip(img, PngOptions{});
}

TEST(PngEncoder, RejectsOtherTypes) {
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_32F, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat()), std::invalid_argument);
}

}  // namespace
}  // namespace abslam::sim
