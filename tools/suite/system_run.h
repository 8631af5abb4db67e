// One run of an external system (docs/systems.md): a fresh working folder, the program started
// directly in its own process group with a time limit, its output normalised to traj.txt, then
// the evaluation. The run's own facts go to run.json; its outcome and note to the record.
#pragma once

#include <filesystem>
#include <functional>

#include "tools/suite/job.h"
#include "tools/suite/results.h"
#include "tools/suite/runner.h"

namespace abslam::suite {

// `dir` is the job's folder (REPORT/jobs/<id>), `seq_dir` the ready sequence. `evaluate` runs
// eval on dir/traj.txt into the record within the given seconds and says whether it gave
// figures.
void ExecuteSystemJob(const Job& job, const std::filesystem::path& seq_dir,
                      const std::filesystem::path& dir, const RunnerOptions& options,
                      Record* record, const std::function<bool(double)>& evaluate);

}  // namespace abslam::suite
