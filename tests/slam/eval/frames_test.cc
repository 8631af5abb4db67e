// Completion and path length against the run's frames (frames.h, EvalOptions::frame_timestamps_s):
// a 100 Hz ground truth against a 30 Hz estimate, as TUM and EuRoC record them; the frame-list
// parser; the frames of a sequence folder.
#include "slam/eval/frames.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "slam/eval/evaluate.h"
#include "slam/util/error.h"

namespace abslam::eval {
namespace {

namespace fs = std::filesystem;

// A circle of radius 5 m at 0.2 rad/s (1 m/s), so the path length over a span is its duration.
Rigid3d OnCircle(double t_s) {
  const double a = 0.2 * t_s;
  return Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())),
                 Eigen::Vector3d(5.0 * std::cos(a), 5.0 * std::sin(a), 0.0));
}

// Ground truth at 100 Hz over 0..30 s; frames at 30 Hz over 5..15 s (300 frames); the estimate
// has 297 of them (three lost), scaled by 3 as a monocular estimate would be.
struct DenseGroundTruth {
  Trajectory gt, est;
  std::vector<double> frames;
  DenseGroundTruth() {
    gt.name = "gt100hz";
    est.name = "est30hz";
    for (int k = 0; k <= 3000; ++k) gt.Add(k / 100.0, OnCircle(k / 100.0));
    for (int i = 0; i < 300; ++i) {
      const double t = 5.0 + i / 30.0;
      frames.push_back(t);
      if (i == 100 || i == 101 || i == 200) continue;
      Rigid3d p = OnCircle(t);
      p.translation *= 3.0;
      est.Add(t, p);
    }
  }
};

TEST(EvalFrames, DenseGroundTruthCountsTrackedFramesAgainstTheFrames) {
  const DenseGroundTruth d;
  EvalOptions o;
  o.frame_timestamps_s = d.frames;
  const EvalResult r = EvaluateTrajectories(d.gt, d.est, o);
  EXPECT_TRUE(r.counted_frames);
  EXPECT_EQ(r.n_gt, 3001u);
  EXPECT_EQ(r.n_pairs, 297u);
  EXPECT_EQ(r.n_frames, 300u);
  EXPECT_EQ(r.n_tracked_frames, 297u);
  EXPECT_DOUBLE_EQ(r.completion, 0.99);
  // Ground truth within the frames' span (4.99 .. 14.98 s, the association window either side):
  // 9.98 s at 1 m/s, not the file's 30 m.
  EXPECT_NEAR(r.path_length_m, 9.98, 1e-3);
  EXPECT_NEAR(r.scale, 1.0 / 3.0, 1e-3);
  EXPECT_NEAR(r.ate_pct, 100.0 * r.ate.rmse / r.path_length_m, 1e-12);
  EXPECT_NE(FormatTable(r).find("tracked 297 of 300 frames (completion 99.0 %)"), std::string::npos)
      << FormatTable(r);
}

TEST(EvalFrames, WithoutFramesTheGroundTruthPosesStandForThem) {
  const DenseGroundTruth d;
  const EvalResult r = EvaluateTrajectories(d.gt, d.est);
  EXPECT_FALSE(r.counted_frames);
  EXPECT_EQ(r.n_frames, 3001u);
  EXPECT_NEAR(r.completion, 297.0 / 3001.0, 1e-12);
  EXPECT_NEAR(r.path_length_m, 30.0, 1e-3);
  EvalOptions o;
  o.frame_timestamps_s = d.frames;
  // The errors at the matched poses are the same; only the divisor of ATE % differs (about 3x).
  const EvalResult with = EvaluateTrajectories(d.gt, d.est, o);
  EXPECT_DOUBLE_EQ(with.ate.rmse, r.ate.rmse);
  EXPECT_NEAR(with.ate_pct / r.ate_pct, 30.0 / 9.98, 1e-3);
}

TEST(EvalFrames, GroundTruthAtTheFrameRateGivesTheSameFiguresWithOrWithoutFrames) {
  // This project's sequences: one ground-truth pose per frame, at the frame's stamp.
  Trajectory gt, est;
  gt.name = "gt";
  est.name = "est";
  std::vector<double> frames;
  for (int i = 0; i < 600; ++i) {
    const double t = 1.0 + i / 30.0;
    frames.push_back(t);
    gt.Add(t, OnCircle(t));
    if (i < 20 || i % 97 == 0) continue;  // late start, a few lost frames
    Rigid3d p = OnCircle(t);
    p.translation += Eigen::Vector3d(0.01 * std::sin(7.0 * t), 0.0, 0.02 * std::cos(5.0 * t));
    est.Add(t, p);
  }
  EvalOptions o;
  o.frame_timestamps_s = frames;
  const EvalResult without = EvaluateTrajectories(gt, est);
  const EvalResult with = EvaluateTrajectories(gt, est, o);
  EXPECT_EQ(with.n_tracked_frames, without.n_pairs);
  EXPECT_EQ(with.completion, without.completion);
  EXPECT_EQ(with.path_length_m, without.path_length_m);
  EXPECT_EQ(with.ate_pct, without.ate_pct);
  EXPECT_EQ(with.rpe_trans.rmse, without.rpe_trans.rmse);
  EXPECT_LT(with.completion, 1.0);
}

TEST(EvalFrames, TimeOffsetMovesTheEstimateOntoTheFrames) {
  DenseGroundTruth d;
  Trajectory shifted;
  shifted.name = "shifted";
  for (size_t i = 0; i < d.est.size(); ++i)
    shifted.Add(d.est.timestamps_s[i] - 100.0, d.est.world_from_cam[i]);
  EvalOptions o;
  o.frame_timestamps_s = d.frames;
  o.t_offset_s = 100.0;
  const EvalResult r = EvaluateTrajectories(d.gt, shifted, o);
  EXPECT_EQ(r.n_tracked_frames, 297u);
}

TEST(EvalFrames, UnorderedFramesAreAnInputError) {
  EvalOptions o;
  o.frame_timestamps_s = {1.0, 2.0, 2.0};
  EXPECT_THROW(o.Check(), InputError);
}

TEST(EvalFrames, ParsesFrameListsAndNamesBadLines) {
  const std::vector<double> t = ParseFrameTimestamps(
      "# timestamp filename\n0.000000\n\n0.103875 rgb/1.png\n  0.207894\t x\r\n", "times.txt");
  EXPECT_EQ(t, (std::vector<double>{0.0, 0.103875, 0.207894}));
  try {
    ParseFrameTimestamps("0.1\nabc\n", "times.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("times.txt:2"), std::string::npos) << e.what();
  }
  try {
    ParseFrameTimestamps("0.2\n0.1\n", "times.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("times.txt:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseFrameTimestamps("# only a comment\n", "empty.txt"), InputError);
  EXPECT_THROW(ReadFrameTimestamps("/nonexistent/times.txt"), InputError);
}

TEST(EvalFrames, SequenceFolderGivesItsFrameStamps) {
  // A KITTI odometry folder of three frames (image_0/, times.txt, calib.txt).
  const fs::path dir =
      fs::temp_directory_path() / ("abslam_eval_frames_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "image_0");
  const cv::Mat image(8, 8, CV_8UC1, cv::Scalar(100));
  for (int i = 0; i < 3; ++i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    ASSERT_TRUE(cv::imwrite((dir / "image_0" / name).string(), image));
  }
  std::ofstream(dir / "times.txt") << "0.000000\n0.103875\n0.207894\n";
  std::ofstream(dir / "calib.txt") << "P0: 100 0 4 0 0 100 4 0 0 0 1 0\n";
  const std::vector<double> t = SequenceFrameTimestamps(dir);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[1], 0.103875, 1e-9);
  EXPECT_NEAR(t[2], 0.207894, 1e-9);
  fs::remove_all(dir);
  EXPECT_THROW(SequenceFrameTimestamps(dir), InputError);
}

}  // namespace
}  // namespace abslam::eval
