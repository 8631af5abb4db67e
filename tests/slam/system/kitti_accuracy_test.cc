// The accuracy level on the real KITTI 07 clip in the deterministic runner, both modes, with the
// mapping cost model's keyframe timing (Tracking.mappingCostFuse 1.35, Tracking.mappingCostBA
// 0.375, no fixed charge; the defaults keep the fixed 0.15 s charge, docs/tracking.md): completion
// at ORB-SLAM3's (0.975) and the ATE (sim3-aligned RMSE over the 90.6 m path) under 0.36 %.
// Label `full`: two clip runs.
#include <gtest/gtest.h>

#include "slam/eval/evaluate.h"
#include "slam/io/sequence.h"
#include "slam/system/system.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {

class KittiAccuracy : public ::testing::TestWithParam<bool> {};

TEST_P(KittiAccuracy, CompletesAtOrbSlam3sLevelWithAteUnderPointThreeSixPercent) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const std::filesystem::path clip = testing_data::KittiClip();
  const Sequence seq = OpenSequence(clip);
  SystemOptions options = MakeSystemOptions(seq, nullptr, GetParam());
  options.deterministic = true;
  options.mapping_cost.fixed_s = 0.0;
  options.mapping_cost.fuse_candidate_us = 1.35;
  options.mapping_cost.ba_observation_us = 0.375;
  std::vector<StampedPose> trajectory;
  const RunSummary summary = RunSequence(seq, options, &trajectory, nullptr);
  eval::Trajectory est;
  est.name = "estimate";
  for (const auto& p : trajectory) est.Add(p.timestamp_ns * 1e-9, p.world_from_cam);
  const eval::EvalResult e =
      eval::EvaluateTrajectories(eval::ReadTumTrajectory(clip / "groundtruth.txt"), est);
  std::printf("mode %s: completion %.3f ATE %.3f %%, keyframes %d\n", GetParam() ? "ab" : "orb",
              e.completion, e.ate_pct, summary.keyframes);
  EXPECT_GE(e.completion, 0.975);
  EXPECT_LE(e.ate_pct, 0.36);
  EXPECT_EQ(summary.maps, 1);
}

INSTANTIATE_TEST_SUITE_P(Modes, KittiAccuracy, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Ab" : "Orb"; });

}  // namespace
}  // namespace abslam
