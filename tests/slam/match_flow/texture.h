// Synthetic images for the flow tests: a smooth random texture (white noise blurred, so that
// KLT has gradients everywhere) and its exact sub-pixel shift.
#pragma once

#include <opencv2/imgproc.hpp>
#include <random>

namespace abslam::testing_texture {

inline cv::Mat Texture(int w, int h, uint32_t seed) {
  cv::Mat noise(h, w, CV_32F);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 255.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) noise.at<float>(y, x) = u(rng);
  cv::Mat blurred;
  cv::GaussianBlur(noise, blurred, cv::Size(0, 0), 2.0);
  cv::normalize(blurred, blurred, 0, 255, cv::NORM_MINMAX);
  cv::Mat out;
  blurred.convertTo(out, CV_8U);
  return out;
}

// Content at x in `img` is at x + (dx, dy) in the result.
inline cv::Mat Shift(const cv::Mat& img, float dx, float dy) {
  cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::Mat out;
  cv::warpAffine(img, out, m, img.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  return out;
}

}  // namespace abslam::testing_texture
