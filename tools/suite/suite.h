// The three workflows behind `abslam suite`, `abslam suite merge` and `abslam stress`:
// collect inputs, build jobs, run them (runner.h), compare with the baseline, write the report.
// Each returns the exit code (0 ok, 1 regression or crashed job) and throws InputError (exit 2)
// on bad input.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tools/suite/aggregate.h"
#include "tools/suite/runner.h"

namespace abslam::suite {

struct SuiteOptions {
  std::vector<std::string> inputs;    // scenario files or folders; empty = {"scenarios"}
  std::string modes = "orb,ab";       // --systems (alias --modes): names or system files
  std::filesystem::path systems_dir;  // where NAME.yaml is looked up; empty: systems/
  SettingsCheck check_settings;       // of the variants' overlays; none: checked when they run
  RunnerOptions runner;
  std::string baseline;  // empty = scenarios/baseline.json when it exists
  bool update_baseline = false;
  bool no_baseline = false;          // compare with nothing (e.g. cut --duration runs)
  bool keep_going = false;           // run the valid scenarios when some fail validation
  std::optional<double> duration_s;  // generate --duration (short suites)
  std::string shard;                 // "K/N"; empty = all jobs
  std::string command_line;          // echoed in the report
};

int RunSuite(const SuiteOptions& options);

struct MergeOptions {
  std::vector<std::filesystem::path> shard_dirs;
  std::filesystem::path report_dir = "out/suite";
  std::string baseline;  // non-empty: re-compare the merged records with this baseline
  std::string command_line;
};

int MergeReports(const MergeOptions& options);

struct StressOptions {
  std::string input;  // scenario YAML or recorded sequence folder with groundtruth.txt
  std::string amplitudes = "0,0.5,1,2,4";
  std::string modes = "orb,ab";       // --systems (alias --modes)
  std::filesystem::path systems_dir;  // empty: systems/
  SettingsCheck check_settings;       // of the variants' overlays (see SuiteOptions)
  int seeds = 1;  // recorded sequences: vibration seeds 0..seeds-1 per amplitude
  double exposure_ms = 10.0;
  std::optional<double> duration_s;
  SuccessCriterion success;  // when a run holds; sets the breakdown too
  RunnerOptions runner;
  std::string command_line;
};

int RunStress(const StressOptions& options);

// The folder of shipped system files: ./systems when it exists, else the source tree's.
std::filesystem::path DefaultSystemsDir();

}  // namespace abslam::suite
