// Scenario tests on generated sequences (short versions of the standard suite): `abslam generate`
// writes a 10 s sequence into a temporary folder, the SLAM runs on it in the deterministic
// runner, and completion and ATE (sim3, % of the ground-truth path) are asserted.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/slam/system/generated_run.h"

namespace abslam {
namespace {

using testing::GeneratedSequence;
using testing::RunAndEvaluate;

void CheckScenario(const std::string& scenario, const std::string& extra) {
  const GeneratedSequence seq(scenario, 10.0, extra);
  ASSERT_TRUE(seq.ok()) << "abslam generate failed for " << scenario;
  const eval::EvalResult e = RunAndEvaluate(seq.dir(), /*ab_mode=*/false);
  std::printf("%s %s orb: completion %.3f ATE %.3f m (%.3f %% of %.1f m)\n", scenario.c_str(),
              extra.c_str(), e.completion, e.ate.rmse, e.ate_pct, e.path_length_m);
  EXPECT_GE(e.completion, 0.95);
  EXPECT_LE(e.ate_pct, 1.0);
}

TEST(GeneratedScenario, SmoothRoadOrb) { CheckScenario("smooth-road", ""); }
TEST(GeneratedScenario, DefaultShakeHalfOrb) { CheckScenario("default", "--shake 0.5"); }

}  // namespace
}  // namespace abslam
