// Child processes for the suite: each pipeline step runs as its own process group, with its
// stdout and stderr appended to a log file and a wall-clock limit enforced by killing the group.
// Times in seconds.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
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

// One run of an external system: executed directly with posix_spawn (no shell), in its own
// process group and working folder, stdin from /dev/null, stdout and stderr into one log capped
// at `log_cap_bytes` (the rest is counted and dropped).
struct SpawnOptions {
  std::filesystem::path cwd;                             // the run's working folder
  std::vector<std::pair<std::string, std::string>> env;  // set on top of the environment
  std::filesystem::path log_path;
  size_t log_cap_bytes = 20u << 20;
  double timeout_s = 0;  // <= 0: no limit
  double grace_s = 5.0;  // after SIGTERM to the group, before SIGKILL
};

struct SpawnResult : ProcessResult {
  long peak_rss_kb = 0;     // wait4's ru_maxrss of the process
  size_t log_bytes = 0;     // written to the log
  size_t log_dropped = 0;   // beyond the cap
  std::string spawn_error;  // why it could not start
};

// Runs argv (argv[0] a path) and waits. On timeout: SIGTERM to the process group, `grace_s`,
// then SIGKILL; after a normal end, whatever is left in the group is killed too, so no child
// the system forked outlives its run.
SpawnResult SpawnSystem(const std::vector<std::string>& argv, const SpawnOptions& options);

// Finds a program name without a slash on PATH (an executable regular file); the name itself
// when not found or when it holds a slash.
std::string FindOnPath(const std::string& name);

// Installs SIGINT/SIGTERM/SIGHUP handlers that kill the process groups of running children
// before the program dies of the signal (finished results are already on disk).
void KillChildrenOnTermination();

// Runs a command and returns its stdout (for `git rev-parse`); empty on any failure.
std::string CaptureOutput(const std::vector<std::string>& argv, double timeout_s = 10.0);

}  // namespace abslam::suite
