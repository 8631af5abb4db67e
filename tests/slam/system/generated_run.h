// Helpers of the generated-scenario SLAM tests: generate a shortened shipped scenario into a
// temporary folder with the abslam binary, run the SLAM in-process (deterministic runner) and
// evaluate against the sequence's ground truth (sim3, ATE in % of the ground-truth path).
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "slam/eval/evaluate.h"
#include "slam/io/sequence.h"
#include "slam/system/system.h"
#include "slam/util/error.h"

namespace abslam::testing {

// A generated sequence folder, removed when the object goes out of scope.
class GeneratedSequence {
 public:
  GeneratedSequence(const std::string& scenario, double duration_s, const std::string& extra = "")
      : dir_(std::filesystem::temp_directory_path() /
             ("abslam-test-" + scenario + "-" + std::to_string(::getpid()))) {
    const std::string cmd = std::string(ABSLAM_BINARY_DIR "/abslam generate ") + ABSLAM_SOURCE_DIR +
                            "/scenarios/" + scenario + ".yaml -o " + dir_.string() +
                            " --duration " + std::to_string(duration_s) + " --quiet --force " +
                            extra;
    ok_ = std::system(cmd.c_str()) == 0;
  }
  ~GeneratedSequence() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  GeneratedSequence(const GeneratedSequence&) = delete;
  GeneratedSequence& operator=(const GeneratedSequence&) = delete;
  bool ok() const { return ok_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  bool ok_ = false;
};

// A deterministic run of a sequence folder evaluated against its groundtruth.txt.
struct EvaluatedRun {
  RunSummary summary;
  std::vector<StampedPose> trajectory;
  eval::EvalResult eval;
};

// `adjust` (optional) changes the options before the run.
inline EvaluatedRun RunDeterministic(const std::filesystem::path& dir, bool ab_mode,
                                     const std::function<void(SystemOptions*)>& adjust = {}) {
  const Sequence seq = OpenSequence(dir);
  SystemOptions options = MakeSystemOptions(seq, nullptr, ab_mode);
  options.deterministic = true;
  if (adjust) adjust(&options);
  EvaluatedRun r;
  r.summary = RunSequence(seq, options, &r.trajectory, nullptr);
  eval::Trajectory est;
  est.name = "estimate";
  for (const auto& p : r.trajectory) est.Add(p.timestamp_ns * 1e-9, p.world_from_cam);
  r.eval = eval::EvaluateTrajectories(eval::ReadTumTrajectory(dir / "groundtruth.txt"), est);
  return r;
}

inline eval::EvalResult RunAndEvaluate(const std::filesystem::path& dir, bool ab_mode) {
  const Sequence seq = OpenSequence(dir);
  SystemOptions options = MakeSystemOptions(seq, nullptr, ab_mode);
  options.deterministic = true;
  std::vector<StampedPose> trajectory;
  RunSequence(seq, options, &trajectory, nullptr);
  const eval::Trajectory gt = eval::ReadTumTrajectory(dir / "groundtruth.txt");
  eval::Trajectory est;
  est.name = "estimate";
  for (const auto& p : trajectory) est.Add(p.timestamp_ns * 1e-9, p.world_from_cam);
  try {
    return eval::EvaluateTrajectories(gt, est);
  } catch (const InputError&) {  // too few tracked frames to align: a run that failed
    eval::EvalResult failed;
    failed.n_gt = gt.size();
    failed.ate_pct = 1e9;
    return failed;
  }
}

}  // namespace abslam::testing
