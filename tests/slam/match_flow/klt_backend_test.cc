// The two KLT backends behind FlowMatcher, through their common interface: each reads the
// pyramids it builds, recovers a known sub-pixel shift, and both keep the same points.
#include "slam/match/klt_backend.h"

#include <gtest/gtest.h>

#include "tests/slam/match_flow/texture.h"

namespace abslam {
namespace {

using testing_texture::Shift;
using testing_texture::Texture;

struct Tracked {
  std::vector<cv::Point2f> uv;
  std::vector<uchar> status;
  size_t pyramid_levels = 0;
};

Tracked TrackShift(const KltBackend& klt, const cv::Mat& a, const cv::Mat& b,
                   const std::vector<cv::Point2f>& from) {
  std::vector<cv::Mat> pa, pb;
  klt.BuildPyramid(a, &pa);
  klt.BuildPyramid(b, &pb);
  Tracked t;
  t.uv = from;
  klt.Track(pa, pb, from, &t.uv, &t.status, 30);
  t.pyramid_levels = pa.size();
  return t;
}

TEST(KltBackend, BothRecoverAShiftAndKeepTheSamePoints) {
  const cv::Mat a = Texture(320, 240, 5);
  const cv::Point2f shift(9.4f, -6.7f);
  const cv::Mat b = Shift(a, shift.x, shift.y);
  std::vector<cv::Point2f> from;
  for (int y = 30; y < 210; y += 15)
    for (int x = 30; x < 290; x += 15) from.emplace_back(x + 0.25f, y + 0.5f);
  KltBackendOptions options;
  const Tracked cv_klt = TrackShift(*MakeOpenCvKlt(options), a, b, from);
  const Tracked own = TrackShift(*MakeOwnKlt(options), a, b, from);
  // OpenCV's pyramid holds each level with its two derivative images.
  EXPECT_EQ(own.pyramid_levels, 4u);
  EXPECT_EQ(cv_klt.pyramid_levels, 8u);
  int kept = 0;
  double worst_truth = 0.0, worst_apart = 0.0;
  for (size_t i = 0; i < from.size(); ++i) {
    ASSERT_EQ(own.status[i], cv_klt.status[i]) << "point " << i;
    if (!own.status[i]) continue;
    ++kept;
    worst_truth = std::max(worst_truth, cv::norm(own.uv[i] - (from[i] + shift)));
    worst_apart = std::max(worst_apart, cv::norm(own.uv[i] - cv_klt.uv[i]));
  }
  EXPECT_GE(kept, static_cast<int>(from.size()) * 9 / 10);
  EXPECT_LT(worst_truth, 0.15);
  EXPECT_LT(worst_apart, 0.05);
}

}  // namespace
}  // namespace abslam
