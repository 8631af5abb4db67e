#include "slam/feature/preprocess.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "slam/util/error.h"

namespace abslam {
namespace {

TEST(ToGrey, GreyPassesThrough) {
  cv::Mat grey(4, 5, CV_8UC1, cv::Scalar(77));
  const cv::Mat out = ToGrey(grey);
  ASSERT_EQ(out.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(out != 77), 0);
}

TEST(ToGrey, BgrAndRgbOrder) {
  // Pure blue in BGR order: grey = 0.114 * 255 = 29; read as RGB it is pure red: 0.299 * 255 = 76.
  cv::Mat bgr(3, 3, CV_8UC3, cv::Scalar(255, 0, 0));
  EXPECT_EQ(ToGrey(bgr, false).at<uint8_t>(1, 1), 29);
  EXPECT_EQ(ToGrey(bgr, true).at<uint8_t>(1, 1), 76);
}

TEST(ToGrey, BgraAnd16Bit) {
  cv::Mat bgra(2, 2, CV_8UC4, cv::Scalar(0, 0, 255, 128));
  EXPECT_EQ(ToGrey(bgra, false).at<uint8_t>(0, 0), 76);
  EXPECT_EQ(ToGrey(bgra, true).at<uint8_t>(0, 0), 29);
  cv::Mat deep(2, 2, CV_16UC1, cv::Scalar(256 * 200));
  const cv::Mat out = ToGrey(deep);
  ASSERT_EQ(out.type(), CV_8UC1);
  EXPECT_EQ(out.at<uint8_t>(1, 1), 200);
}

TEST(ToGrey, EmptyThrows) { EXPECT_THROW(ToGrey(cv::Mat()), InputError); }

TEST(GaussianFilter, OddKernelOnly) {
  cv::Mat grey(9, 9, CV_8UC1, cv::Scalar(0));
  grey.at<uint8_t>(4, 4) = 255;
  EXPECT_THROW(GaussianFilter(grey, 4, 1.0), InputError);
  EXPECT_THROW(GaussianFilter(grey, 3, 0.0), InputError);
  const cv::Mat copy = GaussianFilter(grey, 1, 1.0);
  EXPECT_EQ(copy.at<uint8_t>(4, 4), 255);
  EXPECT_NE(copy.data, grey.data);
  const cv::Mat blurred = GaussianFilter(grey, 7, 2.0);
  EXPECT_LT(blurred.at<uint8_t>(4, 4), 255);
  EXPECT_GT(blurred.at<uint8_t>(4, 4), 0);
  EXPECT_EQ(blurred.at<uint8_t>(4, 3), blurred.at<uint8_t>(3, 4));  // isotropic
  EXPECT_EQ(blurred.at<uint8_t>(0, 0), 0);                          // 7x7 support only
}

}  // namespace
}  // namespace abslam
