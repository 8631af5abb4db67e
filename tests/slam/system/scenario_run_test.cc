// Scenario tests on generated sequences (issue 7 acceptance, short versions): `abslam generate`
// writes a 10 s sequence into a temporary folder, the SLAM runs on it in the deterministic
// runner, and completion and ATE (sim3, % of the ground-truth path) are asserted.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "slam/eval/evaluate.h"
#include "slam/io/sequence.h"
#include "slam/system/system.h"

namespace abslam {
namespace {

namespace fs = std::filesystem;

fs::path Generate(const std::string& scenario, const std::string& extra) {
  const fs::path out = fs::temp_directory_path() /
                       ("abslam-slamcore-" + scenario + "-" + std::to_string(::getpid()));
  const std::string cmd = std::string(ABSLAM_BINARY_DIR "/abslam generate ") + ABSLAM_SOURCE_DIR +
                          "/scenarios/" + scenario + ".yaml -o " + out.string() +
                          " --duration 10 --quiet --force " + extra;
  const int rc = std::system(cmd.c_str());
  if (rc != 0) return {};
  return out;
}

eval::EvalResult RunAndEvaluate(const fs::path& dir, bool ab_mode) {
  const Sequence seq = OpenSequence(dir);
  SystemOptions options = MakeSystemOptions(seq, nullptr, ab_mode);
  options.deterministic = true;
  std::vector<StampedPose> trajectory;
  RunSequence(seq, options, &trajectory, nullptr);
  const eval::Trajectory gt = eval::ReadTumTrajectory(dir / "groundtruth.txt");
  eval::Trajectory est;
  est.name = "estimate";
  for (const auto& p : trajectory) est.Add(p.timestamp_ns * 1e-9, p.world_from_cam);
  return eval::EvaluateTrajectories(gt, est);
}

void CheckScenario(const std::string& scenario, const std::string& extra) {
  const fs::path dir = Generate(scenario, extra);
  ASSERT_FALSE(dir.empty()) << "abslam generate failed for " << scenario;
  const eval::EvalResult e = RunAndEvaluate(dir, /*ab_mode=*/false);
  std::printf("%s %s orb: completion %.3f ATE %.3f m (%.3f %% of %.1f m)\n", scenario.c_str(),
              extra.c_str(), e.completion, e.ate.rmse, e.ate_pct, e.path_length_m);
  EXPECT_GE(e.completion, 0.95);
  EXPECT_LE(e.ate_pct, 1.0);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST(GeneratedScenario, SmoothRoadOrb) { CheckScenario("smooth-road", ""); }
TEST(GeneratedScenario, DefaultShakeHalfOrb) { CheckScenario("default", "--shake 0.5"); }

}  // namespace
}  // namespace abslam
