// The accuracy level on the real KITTI 07 clip in the deterministic runner, both modes.
// KittiAccuracy: with the mapping cost model's keyframe timing (Tracking.mappingCostFuse 1.35,
// Tracking.mappingCostBA 0.375, no fixed charge; the defaults keep the fixed 0.15 s charge,
// docs/tracking.md): completion at ORB-SLAM3's (0.975) and the ATE (sim3-aligned RMSE over the
// 90.6 m path) under 0.40 %. The neighbours' depth prior for new points (Mapping.neighbourDepth*,
// on by default) costs this run a little accuracy in both modes, against the completion it wins
// on the seeded drives (docs/results.md, "The neighbours' depth prior"); the bound holds the
// level with the prior on.
// KittiRadialTerm: at the default settings, with a radial term k1 = 0.02 added to the clip's
// pinhole calibration. The clip's error is scale lost in its two turns, and that residual
// pincushion of the rectified images is its cause (docs/results.md, "KITTI clip: where the
// error comes from"): with it both modes reach ATE 0.30 % and below. The term is a measured
// property of this camera, not a shipped setting; the test guards that tracking and mapping
// reach that level once the camera model is right.
// KittiThreadedRadialTerm: the same camera in the threaded runner (mapping in its own thread,
// so keyframe timing follows the machine's load): over 5 runs the median completion at least
// 0.975 and the median ATE at most 0.30 %.
// Label `full`: fourteen clip runs.
#include <gtest/gtest.h>

#include <algorithm>

#include "slam/eval/evaluate.h"
#include "slam/io/sequence.h"
#include "slam/system/system.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {

class KittiAccuracy : public ::testing::TestWithParam<bool> {};
class KittiRadialTerm : public ::testing::TestWithParam<bool> {};
class KittiThreadedRadialTerm : public ::testing::TestWithParam<bool> {};

// The clip with its residual radial term (see above).
Sequence ClipWithRadialTerm() {
  Sequence seq = OpenSequence(testing_data::KittiClip());
  EXPECT_FALSE(seq.camera.HasDistortion());
  seq.camera.dist[0] = 0.02;
  return seq;
}

struct ClipRun {
  eval::EvalResult eval;
  RunSummary summary;
};

ClipRun RunClip(const Sequence& seq, const SystemOptions& options) {
  std::vector<StampedPose> trajectory;
  ClipRun run;
  run.summary = RunSequence(seq, options, &trajectory, nullptr);
  eval::Trajectory est;
  est.name = "estimate";
  for (const auto& p : trajectory) est.Add(p.timestamp_ns * 1e-9, p.world_from_cam);
  run.eval = eval::EvaluateTrajectories(eval::ReadTumTrajectory(seq.root / "groundtruth.txt"), est);
  return run;
}

// One deterministic clip run at ORB-SLAM3's completion, under max_ate_pct, in one map.
void ExpectLevel(const ClipRun& run, const char* label, double max_ate_pct) {
  const eval::EvalResult& e = run.eval;
  std::printf("%s: completion %.3f ATE %.3f %%, keyframes %d\n", label, e.completion, e.ate_pct,
              run.summary.keyframes);
  EXPECT_GE(e.completion, 0.975);
  EXPECT_LE(e.ate_pct, max_ate_pct);
  EXPECT_EQ(run.summary.maps, 1);
}

TEST_P(KittiAccuracy, CompletesAtOrbSlam3sLevelWithAteUnderPointFourPercent) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const Sequence seq = OpenSequence(testing_data::KittiClip());
  SystemOptions options = MakeSystemOptions(seq, nullptr, GetParam());
  options.deterministic = true;
  options.mapping_cost.fixed_s = 0.0;
  options.mapping_cost.fuse_candidate_us = 1.35;
  options.mapping_cost.ba_observation_us = 0.375;
  ExpectLevel(RunClip(seq, options), GetParam() ? "ab" : "orb", 0.40);
}

TEST_P(KittiRadialTerm, ReachesThreeTenthsPercentWithTheClipsRadialTerm) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const Sequence seq = ClipWithRadialTerm();
  SystemOptions options = MakeSystemOptions(seq, nullptr, GetParam());
  options.deterministic = true;
  ExpectLevel(RunClip(seq, options), GetParam() ? "ab, k1 0.02" : "orb, k1 0.02", 0.30);
}

TEST_P(KittiThreadedRadialTerm, MedianOfFiveRunsIsAtMostThreeTenthsPercent) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const Sequence seq = ClipWithRadialTerm();
  SystemOptions options = MakeSystemOptions(seq, nullptr, GetParam());
  options.deterministic = false;
  std::vector<double> ate, completion;
  for (int r = 0; r < 5; ++r) {
    const ClipRun run = RunClip(seq, options);
    std::printf("mode %s, threaded run %d: completion %.3f ATE %.3f %%\n",
                GetParam() ? "ab" : "orb", r, run.eval.completion, run.eval.ate_pct);
    completion.push_back(run.eval.completion);
    ate.push_back(run.eval.ate_pct);
  }
  std::sort(ate.begin(), ate.end());
  std::sort(completion.begin(), completion.end());
  EXPECT_GE(completion[2], 0.975);
  EXPECT_LE(ate[2], 0.30);
}

INSTANTIATE_TEST_SUITE_P(Modes, KittiAccuracy, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Ab" : "Orb"; });
INSTANTIATE_TEST_SUITE_P(Modes, KittiRadialTerm, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Ab" : "Orb"; });
INSTANTIATE_TEST_SUITE_P(Modes, KittiThreadedRadialTerm, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Ab" : "Orb"; });

}  // namespace
}  // namespace abslam
