// Optical-flow matcher, adaptive budget and rotation histogram against exact synthetic truth.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>
#include <thread>

#include "slam/match/flow_budget.h"
#include "slam/match/flow_matcher.h"
#include "slam/match/keypoint_grid.h"
#include "slam/match/rotation_histogram.h"
#include "slam/util/error.h"
#include "tests/slam/match_flow/texture.h"

namespace abslam {
namespace {

using testing_texture::Shift;
using testing_texture::Texture;

std::vector<FlowQuery> GridQueries(int w, int h, int step) {
  std::vector<FlowQuery> q;
  for (int y = 40; y < h - 40; y += step)
    for (int x = 40; x < w - 40; x += step) q.push_back({cv::Point2f(x, y), cv::Point2f(x, y)});
  return q;
}

TEST(FlowMatcher, RecoversKnownSubpixelShift) {
  const cv::Mat a = Texture(320, 240, 1);
  const float dx = 7.3f, dy = -4.6f;
  FlowMatcher flow(FlowOptions{});
  flow.PushFrame(a);
  EXPECT_FALSE(flow.HasPrevious());
  flow.PushFrame(Shift(a, dx, dy));
  ASSERT_TRUE(flow.HasPrevious());
  const auto queries = GridQueries(320, 240, 20);
  const auto matches = flow.Track(queries, {});
  ASSERT_GE(matches.size(), queries.size() * 9 / 10);
  double worst = 0;
  for (const auto& m : matches) {
    const cv::Point2f truth = queries[m.query].uv_prev + cv::Point2f(dx, dy);
    worst = std::max(worst, cv::norm(m.uv_cur - truth));
    EXPECT_EQ(m.keypoint, -1);
  }
  EXPECT_LT(worst, 0.15);
}

// Flow.opencvKlt: OpenCV's calcOpticalFlowPyrLK and the own kernel keep the same tracks, a few
// hundredths of a pixel apart, through the whole matcher (retry, backward check).
TEST(FlowMatcher, OpenCvKltAndOwnKernelKeepTheSameTracks) {
  const cv::Mat a = Texture(320, 240, 11), b = Shift(a, -12.6f, 8.2f);
  FlowOptions with_opencv, with_own;
  with_opencv.opencv_klt = true;
  with_own.opencv_klt = false;
  FlowMatcher own(with_own), opencv(with_opencv);
  for (FlowMatcher* f : {&own, &opencv}) {
    f->PushFrame(a);
    f->PushFrame(b);
  }
  const auto queries = GridQueries(320, 240, 12);
  const auto m_own = own.Track(queries, {}), m_opencv = opencv.Track(queries, {});
  ASSERT_GE(m_own.size(), queries.size() * 9 / 10);
  ASSERT_EQ(m_own.size(), m_opencv.size());
  double worst = 0;
  for (size_t i = 0; i < m_own.size(); ++i) {
    EXPECT_EQ(m_own[i].query, m_opencv[i].query);
    worst = std::max(worst, cv::norm(m_own[i].uv_cur - m_opencv[i].uv_cur));
  }
  EXPECT_LT(worst, 0.05);
}

TEST(FlowMatcher, BadPredictionFallsBackToZeroMotion) {
  const cv::Mat a = Texture(320, 240, 2);
  FlowMatcher flow(FlowOptions{});
  flow.PushFrame(a);
  flow.PushFrame(Shift(a, 3.0f, 2.0f));
  auto queries = GridQueries(320, 240, 40);
  for (auto& q : queries)
    q.uv_predicted = q.uv_prev + cv::Point2f(150.f, -120.f);  // wildly wrong guess
  const auto matches = flow.Track(queries, {});
  ASSERT_GE(matches.size(), queries.size() * 8 / 10);
  for (const auto& m : matches) {
    EXPECT_LT(cv::norm(m.uv_cur - (queries[m.query].uv_prev + cv::Point2f(3.f, 2.f))), 0.2);
  }
}

TEST(FlowMatcher, ForwardBackwardRejectsUnrelatedImage) {
  FlowMatcher flow(FlowOptions{});
  flow.PushFrame(Texture(320, 240, 3));
  flow.PushFrame(Texture(320, 240, 4));  // nothing in common
  const auto queries = GridQueries(320, 240, 20);
  const auto matches = flow.Track(queries, {});
  EXPECT_LT(matches.size(), queries.size() / 5);
}

// A track whose snap the caller confirms skips the backward pass: on an unrelated image the
// confirmed tracks survive (fb_error_px -1) where the backward check drops almost all others,
// and the unconfirmed ones keep exactly the tracks of a matcher without confirmation. With
// Flow.backwardSnapped every track takes the backward check again.
TEST(FlowMatcher, ConfirmedSnapsSkipTheBackwardPass) {
  const auto queries = GridQueries(320, 240, 20);
  FlowOptions plain_options, checked_options;
  plain_options.backward_snapped = false;
  checked_options.backward_snapped = true;
  FlowMatcher plain(plain_options), checked(checked_options);
  for (FlowMatcher* f : {&plain, &checked}) {
    f->PushFrame(Texture(320, 240, 3));
    f->PushFrame(Texture(320, 240, 4));  // nothing in common
  }
  // A keypoint on every pixel: each forward track inside the image snaps.
  std::vector<cv::KeyPoint> kps;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) kps.emplace_back(cv::Point2f(x, y), 31.f);
  const SnapConfirm even = [](int query, int) { return query % 2 == 0; };
  const auto unconfirmed = plain.Track(queries, kps);
  const auto confirmed = plain.Track(queries, kps, even);
  const auto all_checked = checked.Track(queries, kps, even);
  EXPECT_LT(unconfirmed.size(), queries.size() / 5);
  size_t n_even = 0;
  std::vector<FlowMatch> odd;
  for (const FlowMatch& m : confirmed) {
    if (m.query % 2 == 0) {
      ++n_even;
      EXPECT_EQ(m.fb_error_px, -1.f);
      EXPECT_GE(m.keypoint, 0);
    } else {
      odd.push_back(m);
    }
  }
  EXPECT_GT(n_even, queries.size() / 4);
  std::vector<FlowMatch> odd_unconfirmed;
  for (const FlowMatch& m : unconfirmed)
    if (m.query % 2 == 1) odd_unconfirmed.push_back(m);
  ASSERT_EQ(odd.size(), odd_unconfirmed.size());
  for (size_t k = 0; k < odd.size(); ++k) {
    EXPECT_EQ(odd[k].query, odd_unconfirmed[k].query);
    EXPECT_EQ(odd[k].uv_cur, odd_unconfirmed[k].uv_cur);
    EXPECT_EQ(odd[k].fb_error_px, odd_unconfirmed[k].fb_error_px);
  }
  ASSERT_EQ(all_checked.size(), unconfirmed.size());
  for (size_t k = 0; k < all_checked.size(); ++k)
    EXPECT_EQ(all_checked[k].query, unconfirmed[k].query);
}

TEST(FlowMatcher, GlobalShiftMeasuresShiftsBeyondThePyramidsReach) {
  // A KITTI-like crop (1100 x 220): an 81 px vertical shift is over a third of the height, more
  // than a 3-level pyramid with a 21 px window captures from a zero guess.
  const cv::Mat a = Texture(1100, 220, 9);
  const double dx = 37.0, dy = -81.0;
  FlowMatcher flow(FlowOptions{});
  flow.PushFrame(a);
  EXPECT_FALSE(flow.GlobalShift().has_value());  // no previous frame
  flow.PushFrame(Shift(a, static_cast<float>(dx), static_cast<float>(dy)));
  const std::optional<cv::Point2d> shift = flow.GlobalShift();
  ASSERT_TRUE(shift.has_value());
  EXPECT_NEAR(shift->x, dx, 2.0);
  EXPECT_NEAR(shift->y, dy, 2.0);

  flow.PushFrame(Texture(1100, 220, 10));  // nothing in common: a weak peak, no estimate
  EXPECT_FALSE(flow.GlobalShift().has_value());

  FlowOptions off;
  off.global_shift = false;
  FlowMatcher disabled(off);
  disabled.PushFrame(a);
  disabled.PushFrame(Shift(a, 5.f, 5.f));
  EXPECT_FALSE(disabled.GlobalShift().has_value());
}

TEST(FlowMatcher, GlobalShiftReusesEachFramesSpectrumAndMatchesAFreshMatcher) {
  // Each frame is transformed once and its spectrum kept for the next call; a matcher that
  // skipped calls (spectra computed late) and one that called every frame must agree exactly,
  // and a sub-pixel shift comes out within half a pixel at 640 px (the correlation runs at 320).
  const cv::Mat a = Texture(640, 480, 11);
  const cv::Mat b = Shift(a, 12.5f, 7.25f), c = Shift(a, -20.f, 31.f);
  FlowMatcher every(FlowOptions{}), late(FlowOptions{});
  every.PushFrame(a);
  late.PushFrame(a);
  every.PushFrame(b);
  late.PushFrame(b);
  const std::optional<cv::Point2d> ab = every.GlobalShift();
  ASSERT_TRUE(ab.has_value());
  EXPECT_NEAR(ab->x, 12.5, 0.5);
  EXPECT_NEAR(ab->y, 7.25, 0.5);
  EXPECT_EQ(*every.GlobalShift(), *ab);  // a second call: same figure from the kept spectra
  every.PushFrame(c);
  late.PushFrame(c);
  const std::optional<cv::Point2d> bc = every.GlobalShift(), bc_late = late.GlobalShift();
  ASSERT_TRUE(bc.has_value() && bc_late.has_value());
  EXPECT_EQ(*bc, *bc_late);
  EXPECT_NEAR(bc->x, -32.5, 0.5);
  EXPECT_NEAR(bc->y, 23.75, 0.5);
}

TEST(FlowMatcher, SnapsToNearestKeypointWithinRadius) {
  const cv::Mat a = Texture(320, 240, 5);
  FlowMatcher flow(FlowOptions{});
  flow.PushFrame(a);
  flow.PushFrame(Shift(a, 5.f, 0.f));
  std::vector<FlowQuery> queries = {{cv::Point2f(100, 100), cv::Point2f(100, 100)},
                                    {cv::Point2f(200, 120), cv::Point2f(200, 120)}};
  std::vector<cv::KeyPoint> kps = {
      cv::KeyPoint(cv::Point2f(106.5f, 101.f), 31.f),    // 1.8 px from the track
      cv::KeyPoint(cv::Point2f(210.f, 120.f), 31.f),     // 5 px: too far
      cv::KeyPoint(cv::Point2f(105.0f, 103.5f), 31.f)};  // 3.5 px: too far
  const auto matches = flow.Track(queries, kps);
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_EQ(matches[0].keypoint, 0);
  EXPECT_EQ(matches[1].keypoint, -1);
}

TEST(FlowMatcher, FramesPreparedLateTrackAsFramesPreparedAtOnce) {
  // The filter, pyramid and small image are made on first use: a matcher that tracks and
  // correlates only every third frame gives, on those frames, exactly what one that uses
  // every frame gives; and an anchor kept three frames back measures the summed shift.
  const cv::Mat a = Texture(320, 240, 12);
  const cv::Point2f step(2.5f, -1.5f);
  const auto queries = GridQueries(320, 240, 30);
  FlowMatcher every(FlowOptions{}), sparse(FlowOptions{});
  every.PushFrame(a);
  sparse.PushFrame(a);
  sparse.KeepAnchor();
  for (int i = 1; i <= 6; ++i) {
    const cv::Mat img = Shift(a, step.x * i, step.y * i);
    every.PushFrame(img);
    sparse.PushFrame(img);
    const auto m_every = every.Track(queries, {});
    const std::optional<cv::Point2d> s_every = every.GlobalShift();
    if (i % 3 != 0) continue;
    const auto m_sparse = sparse.Track(queries, {});
    ASSERT_EQ(m_sparse.size(), m_every.size());
    for (size_t k = 0; k < m_every.size(); ++k) {
      EXPECT_EQ(m_sparse[k].query, m_every[k].query);
      EXPECT_EQ(m_sparse[k].uv_cur, m_every[k].uv_cur);
    }
    ASSERT_TRUE(s_every.has_value());
    EXPECT_EQ(*sparse.GlobalShift(), *s_every);
    const std::optional<cv::Point2d> from_anchor = sparse.ShiftFromAnchor();
    ASSERT_TRUE(from_anchor.has_value());
    EXPECT_NEAR(from_anchor->x, 3 * step.x, 0.5);
    EXPECT_NEAR(from_anchor->y, 3 * step.y, 0.5);
    sparse.KeepAnchor();
  }
}

TEST(FlowMatcher, PreparedOnAnotherThreadGivesTheSameTracksAndShift) {
  const cv::Mat a = Texture(320, 240, 13);
  const auto queries = GridQueries(320, 240, 30);
  FlowMatcher lazy(FlowOptions{}), prepared(FlowOptions{});
  for (int i = 0; i < 3; ++i) {
    const cv::Mat img = Shift(a, 4.f * i, -2.f * i);
    lazy.PushFrame(img);
    prepared.PushFrame(img);
    std::thread worker([&] { prepared.Prepare(); });
    worker.join();
    const auto m_lazy = lazy.Track(queries, {}), m_prepared = prepared.Track(queries, {});
    ASSERT_EQ(m_prepared.size(), m_lazy.size());
    for (size_t k = 0; k < m_lazy.size(); ++k) EXPECT_EQ(m_prepared[k].uv_cur, m_lazy[k].uv_cur);
    EXPECT_EQ(prepared.GlobalShift().has_value(), i > 0);
    if (i > 0) {
      EXPECT_EQ(*prepared.GlobalShift(), *lazy.GlobalShift());
      EXPECT_NEAR(prepared.GlobalShift()->x, 4.0, 0.5);
    }
  }
}

TEST(KeypointGrid, NearestWithinRadiusAndTiesToTheLowerIndex) {
  std::vector<cv::KeyPoint> kps = {
      cv::KeyPoint(cv::Point2f(10.f, 10.f), 31.f), cv::KeyPoint(cv::Point2f(13.f, 10.f), 31.f),
      cv::KeyPoint(cv::Point2f(7.f, 10.f), 31.f), cv::KeyPoint(cv::Point2f(100.f, 50.f), 31.f)};
  const KeypointGrid grid(kps, cv::Size(128, 64), 6.f);
  EXPECT_EQ(grid.Nearest(cv::Point2f(12.f, 10.f), 3.f), 1);     // 1 px from #1, 2 from #0
  EXPECT_EQ(grid.Nearest(cv::Point2f(8.5f, 10.f), 3.f), 0);     // 1.5 px from #0 and #2
  EXPECT_EQ(grid.Nearest(cv::Point2f(100.f, 53.f), 3.f), 3);    // exactly on the radius
  EXPECT_EQ(grid.Nearest(cv::Point2f(100.f, 53.5f), 3.f), -1);  // just outside
  EXPECT_EQ(grid.Nearest(cv::Point2f(60.f, 30.f), 3.f), -1);
}

TEST(FlowMatcher, OptionsAreChecked) {
  FlowOptions o;
  o.window = 20;
  try {
    FlowMatcher f(o);
    FAIL() << "even window accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Flow.window"), std::string::npos);
  }
  o = FlowOptions{};
  o.gaussian_sigma = 0.0;
  EXPECT_THROW(FlowMatcher{o}, InputError);
}

TEST(SelectSpreadPoints, CoversTheGridBeforeTakingSeconds) {
  // 1000 candidates crowded into the top-left quarter plus one per cell elsewhere.
  std::vector<cv::Point2f> uv;
  std::vector<float> score;
  for (int i = 0; i < 1000; ++i) {
    uv.emplace_back(static_cast<float>(i % 40), static_cast<float>(i / 40));
    score.push_back(100.f + i);
  }
  for (int cy = 0; cy < 4; ++cy)
    for (int cx = 0; cx < 4; ++cx) {
      uv.emplace_back(cx * 160.f + 80.f, cy * 120.f + 60.f);
      score.push_back(1.f);
    }
  const auto sel = SelectSpreadPoints(uv, score, cv::Size(640, 480), 20, 4, 4);
  ASSERT_EQ(sel.size(), 20u);
  int lone = 0;
  for (int i : sel) lone += i >= 1000;
  EXPECT_EQ(lone, 15);  // every other cell contributes its only point
  EXPECT_EQ(SelectSpreadPoints(uv, score, cv::Size(640, 480), 5000).size(), uv.size());
}

TEST(FlowBudget, DoublesOnShortageAndStepsBackWithHysteresis) {
  FlowBudgetOptions o;
  o.initial = 500;
  o.min_budget = 100;
  o.max_budget = 2000;
  o.shortage_threshold = 50;
  o.comfort_margin = 50;
  o.calm_frames = 3;
  FlowBudget b(o);
  EXPECT_EQ(b.budget(), 500);
  b.Update(20, 5000);
  EXPECT_EQ(b.budget(), 1000);
  b.Update(20, 5000);
  EXPECT_EQ(b.budget(), 2000);
  b.Update(20, 5000);
  EXPECT_EQ(b.budget(), 2000);  // capped
  b.Update(70, 5000);           // inside the hysteresis band: unchanged
  b.Update(70, 5000);
  b.Update(70, 5000);
  EXPECT_EQ(b.budget(), 2000);
  b.Update(200, 5000);
  b.Update(200, 5000);
  EXPECT_EQ(b.budget(), 2000);  // not yet calm_frames
  b.Update(200, 5000);
  EXPECT_EQ(b.budget(), 1250);  // half the excess over the start
  for (int i = 0; i < 30; ++i) b.Update(200, 5000);
  EXPECT_EQ(b.budget(), 500);  // back to the start, never below
  b.Update(10, 700);
  EXPECT_EQ(b.budget(), 700);  // capped by the points available
  b.Reset();
  EXPECT_EQ(b.budget(), 500);
}

TEST(FlowBudget, FixedWhenNotAdaptiveAndChecksOptions) {
  FlowBudgetOptions o;
  o.adaptive = false;
  FlowBudget b(o);
  b.Update(0, 5000);
  EXPECT_EQ(b.budget(), o.initial);
  o.initial = 0;
  o.min_budget = 0;
  EXPECT_THROW(FlowBudget{o}, InputError);
}

TEST(RotationConsistency, KeepsDominantRotationAndDropsOutliers) {
  std::vector<float> d;
  for (int i = 0; i < 100; ++i) d.push_back(10.f + (i % 5) - 2.f);  // consistent ~10 deg
  for (int i = 0; i < 5; ++i) d.push_back(180.f + 3.f * i);         // 5 strays (< 10% of 100)
  d.push_back(-350.f);                                              // = 10 deg
  const auto keep = RotationConsistency(d);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(keep[i]) << i;
  for (int i = 100; i < 105; ++i) EXPECT_FALSE(keep[i]) << i;
  EXPECT_TRUE(keep[105]);
  // Near-zero differences of both signs fall into one bin and survive together.
  const auto keep0 = RotationConsistency({-2.f, 2.f, 359.f, 1.f, 90.f});
  EXPECT_TRUE(keep0[0] && keep0[1] && keep0[2] && keep0[3]);
  EXPECT_TRUE(keep0[4]);  // a second bin with >= 10% of the fullest is also kept
}

TEST(RotationConsistency, OrbSlamQuirkBinsThirtyDegrees) {
  // With the quirk, 5 and 14 deg share bin 0 (round(x/30)); 359 deg lands in bin 12.
  const auto keep = RotationConsistency({5.f, 14.f, 3.f, 359.f, 100.f, 101.f, 200.f}, 30, true);
  EXPECT_TRUE(keep[0] && keep[1] && keep[2]);
  EXPECT_TRUE(keep[4] && keep[5]);  // bin 3 is the second fullest
  // Bins 7 (200) and 12 (359) tie for third place; the lower bin wins, so only three are kept.
  EXPECT_TRUE(keep[6]);
  EXPECT_FALSE(keep[3]);
}

}  // namespace
}  // namespace abslam
