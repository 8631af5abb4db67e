// The two KLT backends behind FlowMatcher, through their common interface: each reads the
// pyramids it builds, recovers a known sub-pixel shift, and both keep the same points, on a
// synthetic texture and on real frames.
#include "slam/match/klt_backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/match/flow_matcher.h"
#include "tests/common/real_data.h"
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

// Real frames: the first frames of the KITTI clip, corners of each frame tracked into the next
// through the whole matcher (prediction by the image shift, retry, backward check) with each
// backend. They keep the same points and the same tracks to far below a pixel.
TEST(KltBackend, BothKeepTheSameTracksOnRealFrames) {
  if (!testing_data::HaveKittiClip()) GTEST_SKIP() << testing_data::KittiClipMissing();
  FlowOptions with_opencv, with_own;
  with_opencv.opencv_klt = true;
  with_own.opencv_klt = false;
  FlowMatcher opencv(with_opencv), own(with_own);
  int queried = 0, kept_opencv = 0, kept_own = 0, kept_one = 0;
  std::vector<double> apart;
  cv::Mat previous;
  for (int i = 0; i < 16; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    const cv::Mat grey =
        cv::imread((testing_data::KittiClip() / "image_0" / name).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(grey.empty()) << name;
    opencv.PushFrame(grey);
    own.PushFrame(grey);
    if (!previous.empty()) {
      std::vector<cv::Point2f> corners;
      cv::goodFeaturesToTrack(previous, corners, 150, 0.01, 10);
      const auto shift = opencv.GlobalShift();
      const cv::Point2f s = shift ? cv::Point2f(shift->x, shift->y) : cv::Point2f();
      std::vector<FlowQuery> queries;
      for (const cv::Point2f& c : corners) queries.push_back({c, c + s});
      const auto m_opencv = opencv.Track(queries, {}), m_own = own.Track(queries, {});
      std::vector<int> at_opencv(queries.size(), -1), at_own(queries.size(), -1);
      for (size_t k = 0; k < m_opencv.size(); ++k) at_opencv[m_opencv[k].query] = k;
      for (size_t k = 0; k < m_own.size(); ++k) at_own[m_own[k].query] = k;
      for (size_t q = 0; q < queries.size(); ++q) {
        if (at_opencv[q] >= 0 && at_own[q] >= 0)
          apart.push_back(cv::norm(m_opencv[at_opencv[q]].uv_cur - m_own[at_own[q]].uv_cur));
        else if (at_opencv[q] >= 0 || at_own[q] >= 0)
          ++kept_one;
      }
      queried += static_cast<int>(queries.size());
      kept_opencv += static_cast<int>(m_opencv.size());
      kept_own += static_cast<int>(m_own.size());
    }
    previous = grey;
  }
  ASSERT_GT(queried, 1500);
  EXPECT_GT(kept_opencv, queried * 8 / 10);
  EXPECT_LE(kept_one, kept_opencv / 100);
  ASSERT_FALSE(apart.empty());
  std::sort(apart.begin(), apart.end());
  EXPECT_LT(apart[apart.size() / 2], 0.001);
  EXPECT_LT(apart.back(), 0.05);
}

}  // namespace
}  // namespace abslam
