// Image preprocessing shared by the ORB path and the optical-flow path.
#pragma once

#include <opencv2/core.hpp>

namespace abslam {

// 8-bit grey from grey, BGR, RGB (rgb=true), BGRA or 16-bit input (top byte kept).
// Throws InputError on empty input or an unsupported type.
cv::Mat ToGrey(const cv::Mat& image, bool rgb = false);

// Gaussian filter with an odd kernel size (>= 1; 1 means a copy) and sigma > 0.
cv::Mat GaussianFilter(const cv::Mat& grey, int kernel_size, double sigma);

}  // namespace abslam
