// Child processes for the suite: each pipeline step runs as its own process group, with its
// stdout and stderr appended to a log file and a wall-clock limit enforced by killing the group.
// Times in seconds.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace abslam::suite {

struct ProcessResult {
  bool started = false;    // false when fork/exec failed (the log says why)
  int exit_code = -1;      // valid when exited
  bool exited = false;     // normal exit
  int term_signal = 0;     // signal that ended it, when killed or crashed
  bool timed_out = false;  // killed because the limit passed
  double wall_s = 0.0;

  bool Ok() const { return started && exited && exit_code == 0 && !timed_out; }
  // "exit 3", "signal 11 (Segmentation fault)", "timed out after 12.0 s", ...
  std::string Describe() const;
};

// Runs argv[0] with the arguments argv[1..], cwd unchanged, stdin from /dev/null, stdout and
// stderr appended to `log_path` (created when missing). `timeout_s` <= 0 means no limit.
// The command line is written to the log first.
ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::filesystem::path& log_path, double timeout_s);

// Installs SIGINT/SIGTERM/SIGHUP handlers that kill the process groups of running children
// before the program dies of the signal (finished results are already on disk).
void KillChildrenOnTermination();

// Runs a command and returns its stdout (for `git rev-parse`); empty on any failure.
std::string CaptureOutput(const std::vector<std::string>& argv, double timeout_s = 10.0);

}  // namespace abslam::suite
