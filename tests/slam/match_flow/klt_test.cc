// The KLT kernel against exact synthetic shifts, against OpenCV's calcOpticalFlowPyrLK (the
// same algorithm in fixed point), and its two code paths against each other.
#include "slam/match/klt.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <random>

#include "tests/slam/match_flow/texture.h"

namespace abslam {
namespace {

using testing_texture::Shift;
using testing_texture::Texture;

std::vector<cv::Point2f> Grid(int w, int h, int margin, int step) {
  std::vector<cv::Point2f> p;
  for (int y = margin; y < h - margin; y += step)
    for (int x = margin; x < w - margin; x += step) p.emplace_back(x + 0.3f, y + 0.6f);
  return p;
}

struct Pair {
  std::vector<cv::Mat> a, b;
  Pair(const cv::Mat& ia, const cv::Mat& ib, int window = 21, int levels = 3) {
    BuildKltPyramid(ia, window, levels, &a);
    BuildKltPyramid(ib, window, levels, &b);
  }
};

TEST(Klt, RecoversAShiftBeyondOneLevelsReach) {
  const cv::Mat a = Texture(320, 240, 1);
  const float dx = 17.3f, dy = -11.6f;
  const Pair p(a, Shift(a, dx, dy));
  ASSERT_EQ(p.a.size(), 4u);
  const std::vector<cv::Point2f> from = Grid(320, 240, 40, 20);
  std::vector<cv::Point2f> to = from;
  std::vector<uchar> status;
  KltTrack(p.a, p.b, from, &to, &status, KltParams{});
  // Within 0.1 px: the shifted image's cubic interpolation itself is off by a few hundredths.
  int good = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    if (!status[i]) continue;
    const cv::Point2f e = to[i] - from[i] - cv::Point2f(dx, dy);
    good += std::hypot(e.x, e.y) < 0.1 ? 1 : 0;
  }
  EXPECT_GE(good, static_cast<int>(from.size()) * 95 / 100);
}

TEST(Klt, AgreesWithOpenCv) {
  const cv::Mat a = Texture(640, 480, 2);
  const cv::Mat b = Shift(a, 6.4f, 3.7f);
  const Pair p(a, b);
  const std::vector<cv::Point2f> from = Grid(640, 480, 30, 23);
  std::vector<cv::Point2f> ours = from, theirs = from;
  std::vector<uchar> s_ours, s_theirs;
  std::vector<float> err;
  KltTrack(p.a, p.b, from, &ours, &s_ours, KltParams{});
  cv::calcOpticalFlowPyrLK(
      a, b, from, theirs, s_theirs, err, cv::Size(21, 21), 3,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01),
      cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<double> diff;
  for (size_t i = 0; i < from.size(); ++i) {
    EXPECT_EQ(s_ours[i], s_theirs[i]) << i;
    if (s_ours[i] && s_theirs[i]) diff.push_back(cv::norm(ours[i] - theirs[i]));
  }
  ASSERT_GT(diff.size(), from.size() * 9 / 10);
  std::sort(diff.begin(), diff.end());
  EXPECT_LT(diff[diff.size() / 2], 0.02);
  EXPECT_LT(diff[diff.size() * 95 / 100], 0.05);
}

TEST(Klt, LosesFlatWindowsAndPointsOutOfReach) {
  cv::Mat a(240, 320, CV_8UC1, cv::Scalar(90));
  Texture(160, 240, 3).copyTo(a(cv::Rect(0, 0, 160, 240)));  // left half textured
  const Pair p(a, a);
  const std::vector<cv::Point2f> from = {{60, 120}, {260, 120}, {60, 120}};
  std::vector<cv::Point2f> to = {{60, 120}, {260, 120}, {-500, 120}};
  std::vector<uchar> status;
  KltTrack(p.a, p.b, from, &to, &status, KltParams{});
  EXPECT_EQ(status[0], 1);
  EXPECT_NEAR(to[0].x, 60.f, 0.01f);
  EXPECT_EQ(status[1], 0);  // flat: no texture to track
  EXPECT_EQ(status[2], 0);  // its guess is out of every level's reach
}

TEST(Klt, BothCodePathsGiveTheSameBytes) {
  if (!KltUsesAvx2()) GTEST_SKIP() << "no AVX2 on this CPU: one code path only";
  const cv::Mat a = Texture(640, 480, 4);
  const Pair p(a, Shift(a, -9.1f, 5.3f));
  const std::vector<cv::Point2f> from = Grid(640, 480, 5, 17);  // near the borders too
  std::vector<cv::Point2f> avx2 = from, base = from;
  std::vector<uchar> s_avx2, s_base;
  KltTrack(p.a, p.b, from, &avx2, &s_avx2, KltParams{}, KltKernel::kAvx2);
  KltTrack(p.a, p.b, from, &base, &s_base, KltParams{}, KltKernel::kBase);
  EXPECT_EQ(s_avx2, s_base);
  ASSERT_EQ(avx2.size(), base.size());
  int moved = 0;
  for (size_t i = 0; i < avx2.size(); ++i) {
    EXPECT_EQ(avx2[i].x, base[i].x) << i;
    EXPECT_EQ(avx2[i].y, base[i].y) << i;
    moved += avx2[i] != from[i] ? 1 : 0;
  }
  EXPECT_GT(moved, static_cast<int>(from.size()) / 2);
}

TEST(Klt, PyramidReusesItsBuffersAndStopsAtTheWindow) {
  const cv::Mat a = Texture(640, 480, 5), b = Texture(640, 480, 6);
  std::vector<cv::Mat> pyr;
  BuildKltPyramid(a, 21, 3, &pyr);
  ASSERT_EQ(pyr.size(), 4u);
  const uchar* data = pyr[1].data;
  BuildKltPyramid(b, 21, 3, &pyr);
  EXPECT_EQ(pyr[1].data, data);
  EXPECT_EQ(cv::countNonZero(pyr[0] != b), 0);
  cv::Mat down;
  cv::pyrDown(b, down);
  EXPECT_EQ(cv::countNonZero(pyr[1] != down), 0);
  cv::Size whole;
  cv::Point ofs;
  pyr[3].locateROI(whole, ofs);
  EXPECT_EQ(ofs.x, KltPyramidBorder(21));
  std::vector<cv::Mat> small;
  BuildKltPyramid(Texture(100, 60, 7), 21, 3, &small);
  EXPECT_EQ(small.size(), 2u);  // 50x30 still holds a window, 25x15 does not
}

}  // namespace
}  // namespace abslam
