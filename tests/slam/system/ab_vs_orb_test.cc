// AB against ORB as comparisons within one run: both modes on the same short
// generated sequence. On a smooth road AB may not lose accuracy against ORB (at most 1.05x its
// ATE); on a heavy bumpy road AB completes with ATE <= 1.5 % of the path, and either ORB fails to
// complete or AB's ATE is at most 2/3 of ORB's.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/slam/system/generated_run.h"

namespace abslam {
namespace {

using testing::GeneratedSequence;
using testing::RunAndEvaluate;

void Print(const char* what, const char* mode, const eval::EvalResult& e) {
  std::printf("%s %s: completion %.3f ATE %.3f %% of %.1f m\n", what, mode, e.completion, e.ate_pct,
              e.path_length_m);
}

TEST(AbVsOrb, SmoothRoadNoPrecisionLoss) {
  const GeneratedSequence seq("smooth-road", 8.0);
  ASSERT_TRUE(seq.ok()) << "abslam generate failed";
  const eval::EvalResult orb = RunAndEvaluate(seq.dir(), false);
  const eval::EvalResult ab = RunAndEvaluate(seq.dir(), true);
  Print("smooth-road 8 s", "orb", orb);
  Print("smooth-road 8 s", "ab", ab);
  EXPECT_GE(ab.completion, 0.95);
  EXPECT_GE(orb.completion, 0.95);
  EXPECT_LE(ab.ate_pct, 1.05 * orb.ate_pct);
}

TEST(AbVsOrb, HeavyBumpsAbHolds) {
  const GeneratedSequence seq("high-speed-bumps-snowy-day", 8.0);
  ASSERT_TRUE(seq.ok()) << "abslam generate failed";
  const eval::EvalResult orb = RunAndEvaluate(seq.dir(), false);
  const eval::EvalResult ab = RunAndEvaluate(seq.dir(), true);
  Print("high-speed-bumps-snowy-day 8 s", "orb", orb);
  Print("high-speed-bumps-snowy-day 8 s", "ab", ab);
  EXPECT_GE(ab.completion, 0.95);
  EXPECT_LE(ab.ate_pct, 1.5);
  const bool orb_failed = orb.completion < 0.95;
  EXPECT_TRUE(orb_failed || ab.ate_pct <= 2.0 / 3.0 * orb.ate_pct)
      << "ORB completed (" << orb.completion << ") and AB's ATE " << ab.ate_pct
      << " % is above 2/3 of ORB's " << orb.ate_pct << " %";
}

}  // namespace
}  // namespace abslam
