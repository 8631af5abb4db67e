// Runs suite jobs: for each job's sequence, `abslam generate` (scenario) or `abslam shake`
// (recorded folder) into a content-keyed cache, then `abslam run --deterministic` and
// `abslam eval --json --plot`, each as its own child process with a time limit, N at once.
// Per-job files go to REPORT/jobs/<job id>/; result.json there is written atomically last.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tools/suite/job.h"
#include "tools/suite/progress.h"
#include "tools/suite/results.h"

namespace abslam::suite {

struct RunnerOptions {
  std::string abslam_exe = "/proc/self/exe";  // program whose subcommands are called
  std::filesystem::path report_dir = "out/suite";
  std::filesystem::path cache_dir = "out/cache";
  int parallel = 1;            // jobs at once (-j)
  double job_timeout_s = 900;  // per step group: generate/shake, and run + eval together
  bool resume = false;         // keep results of jobs that completed before
  bool plots = true;           // ask eval for a trajectory plot
  ProgressStyle progress = ProgressStyle::kLines;  // stderr: status line, lines, or nothing
  void Check() const;                              // throws InputError
};

// Per-job folder, relative to the report folder.
std::filesystem::path JobDir(const Job& job);

// Runs the jobs and returns their records in job order (status pass/failed, no baseline yet).
std::vector<Record> RunJobs(const std::vector<Job>& jobs, const RunnerOptions& options);

}  // namespace abslam::suite
