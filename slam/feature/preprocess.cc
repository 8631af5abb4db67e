#include "slam/feature/preprocess.h"

#include <opencv2/imgproc.hpp>
#include <string>

#include "slam/util/error.h"

namespace abslam {

namespace {
// 16-bit input keeps its top byte; 32-bit float input is taken as [0, 1].
cv::Mat To8Bit(const cv::Mat& image) {
  switch (image.depth()) {
    case CV_8U:
      return image;
    case CV_16U: {
      cv::Mat out;
      image.convertTo(out, CV_8U, 1.0 / 256.0);
      return out;
    }
    case CV_32F: {
      cv::Mat out;
      image.convertTo(out, CV_8U, 255.0);
      return out;
    }
    default:
      throw InputError("ToGrey: unsupported image depth " + std::to_string(image.depth()) +
                       " (expected 8-bit, 16-bit or float)");
  }
}
}  // namespace

cv::Mat ToGrey(const cv::Mat& image, bool rgb) {
  Require(!image.empty(), "ToGrey: empty image");
  const cv::Mat image_8u = To8Bit(image);
  cv::Mat grey;
  switch (image_8u.channels()) {
    case 1:
      grey = image_8u;
      break;
    case 3:
      cv::cvtColor(image_8u, grey, rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(image_8u, grey, rgb ? cv::COLOR_RGBA2GRAY : cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw InputError("ToGrey: unsupported channel count " + std::to_string(image_8u.channels()) +
                       " (expected 1, 3 or 4)");
  }
  return grey;
}

cv::Mat GaussianFilter(const cv::Mat& grey, int kernel_size, double sigma) {
  Require(!grey.empty(), "GaussianFilter: empty image");
  Require(kernel_size >= 1 && kernel_size % 2 == 1,
          "GaussianFilter: kernel_size must be odd and >= 1, got " + std::to_string(kernel_size));
  Require(sigma > 0.0, "GaussianFilter: sigma must be > 0, got " + std::to_string(sigma));
  if (kernel_size == 1) return grey.clone();
  cv::Mat out;
  cv::GaussianBlur(grey, out, cv::Size(kernel_size, kernel_size), sigma, sigma,
                   cv::BORDER_REFLECT_101);
  return out;
}

}  // namespace abslam
