// Scenario tests on the real KITTI 07 clip (160 frames, 1226x370, 90.6 m): the full SLAM in
// the deterministic runner, both modes, ATE with sim3 alignment against groundtruth.txt, and
// two runs byte-identical.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "slam/eval/evaluate.h"
#include "slam/io/sequence.h"
#include "slam/system/system.h"
#include "tests/common/real_data.h"

namespace abslam {
namespace {

const std::filesystem::path kClip = testing_data::KittiClip();

struct RunResult {
  RunSummary summary;
  std::vector<StampedPose> trajectory;
  std::vector<FrameStats> stats;
};

RunResult RunClip(bool ab_mode) {
  const Sequence seq = OpenSequence(kClip);
  SystemOptions options = MakeSystemOptions(seq, nullptr, ab_mode);
  options.deterministic = true;
  RunResult r;
  r.summary = RunSequence(seq, options, &r.trajectory, &r.stats);
  return r;
}

eval::EvalResult Evaluate(const std::vector<StampedPose>& trajectory) {
  const eval::Trajectory gt = eval::ReadTumTrajectory(kClip / "groundtruth.txt");
  eval::Trajectory est;
  est.name = "estimate";
  for (const auto& p : trajectory) est.Add(p.timestamp_ns * 1e-9, p.world_from_cam);
  return eval::EvaluateTrajectories(gt, est);
}

// Everything of a STATS row but the wall-clock timing, which no run can reproduce.
std::string StatsWithoutTiming(const std::vector<FrameStats>& rows) {
  std::ostringstream s;
  for (const auto& r : rows) {
    s << r.timestamp_ns << ',' << r.state << ',' << r.n_features << ',' << r.n_orb_matches << ','
      << r.n_flow_matches << ',' << r.n_inliers << ',' << r.flow_budget << ',' << r.map_points
      << ',' << r.keyframes << ',' << r.map_id << '\n';
  }
  return s.str();
}

std::string TrajectoryText(const std::vector<StampedPose>& poses) {
  std::ostringstream s;
  s.precision(17);
  for (const auto& p : poses) {
    const auto& q = p.world_from_cam.rotation;
    const auto& t = p.world_from_cam.translation;
    s << p.timestamp_ns << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' '
      << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  return s.str();
}

class KittiClip : public ::testing::TestWithParam<bool> {};

// One test per mode: two deterministic runs (identical), the first evaluated.
TEST_P(KittiClip, CompletesWithAteUnderOnePercentAndIsDeterministic) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const RunResult r = RunClip(GetParam());
  const eval::EvalResult e = Evaluate(r.trajectory);
  RecordProperty("completion", std::to_string(e.completion));
  RecordProperty("ate_pct", std::to_string(e.ate_pct));
  std::printf("mode %s: completion %.3f ATE %.3f m (%.3f %%), keyframes %d, track_ms median %.1f\n",
              GetParam() ? "ab" : "orb", e.completion, e.ate.rmse, e.ate_pct, r.summary.keyframes,
              r.summary.track_ms_median);
  EXPECT_GE(e.completion, 0.95);
  EXPECT_LE(e.ate_pct, 1.0);
  const RunResult again = RunClip(GetParam());
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_EQ(TrajectoryText(r.trajectory), TrajectoryText(again.trajectory));
  EXPECT_EQ(StatsWithoutTiming(r.stats), StatsWithoutTiming(again.stats));
}

INSTANTIATE_TEST_SUITE_P(Modes, KittiClip, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "ab" : "orb"; });

}  // namespace
}  // namespace abslam
