// Forced loss in a rendered run: town-loop with a 1.5 s camera blackout (black frames) halfway
// round the first lap. Tracking is lost, the tracker starts a second map after the timeout,
// and when that map comes back to the route's start the loop stage finds the first map again
// and welds it in. Both modes, deterministic runner: one map at the end after a merge,
// completion >= 0.9.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/slam/system/generated_run.h"

namespace abslam {
namespace {

constexpr double kBlackoutStartS = 27.0;  // about half of the 54 s lap
constexpr double kBlackoutS = 1.5;
// Past the end of the first lap (54 s), where the second map meets the first one's start.
constexpr double kDurationS = 64.0;

class Blackout : public ::testing::TestWithParam<bool> {
 protected:
  static void SetUpTestSuite() {
    sequence_ = new testing::GeneratedSequence("town-loop", kDurationS);
    if (!sequence_->ok()) return;
    const Sequence seq = OpenSequence(sequence_->dir());
    for (const SequenceFrame& f : seq.frames) {
      const double t = f.timestamp_ns * 1e-9;
      if (t < kBlackoutStartS || t >= kBlackoutStartS + kBlackoutS) continue;
      const cv::Mat image = cv::imread(f.image_path.string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(image.empty()) << f.image_path;
      ASSERT_TRUE(cv::imwrite(f.image_path.string(), cv::Mat::zeros(image.size(), image.type())));
      ++black_frames_;
    }
  }
  static void TearDownTestSuite() {
    delete sequence_;
    sequence_ = nullptr;
  }
  static testing::GeneratedSequence* sequence_;
  static int black_frames_;
};

testing::GeneratedSequence* Blackout::sequence_ = nullptr;
int Blackout::black_frames_ = 0;

TEST_P(Blackout, EndsWithOneMapAfterAMerge) {
  ASSERT_TRUE(sequence_->ok());
  ASSERT_EQ(black_frames_, 45);  // 1.5 s at 30 fps
  const testing::EvaluatedRun r = testing::RunDeterministic(sequence_->dir(), GetParam());
  const RunSummary& s = r.summary;
  const eval::EvalResult& e = r.eval;
  std::printf(
      "mode %s: maps %d, merges %zu, loops %zu, relocalisations %d, completion %.3f, ATE "
      "%.3f %%\n",
      GetParam() ? "ab" : "orb", s.maps, s.merges.size(), s.loops.size(), s.relocalisations,
      e.completion, e.ate_pct);
  RecordProperty("completion", std::to_string(e.completion));
  RecordProperty("ate_pct", std::to_string(e.ate_pct));
  EXPECT_EQ(s.maps, 1);
  ASSERT_GE(s.merges.size(), 1u);
  EXPECT_GT(s.merges[0].timestamp_ns * 1e-9, kBlackoutStartS + kBlackoutS);
  EXPECT_LT(s.merges[0].map, s.merges[0].into_map);
  EXPECT_GE(e.completion, 0.9);
}

INSTANTIATE_TEST_SUITE_P(Modes, Blackout, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "ab" : "orb"; });

}  // namespace
}  // namespace abslam
