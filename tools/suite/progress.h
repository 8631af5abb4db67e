// Progress of long work (suite and stress jobs, frames of `run`) on stderr. On a terminal: one
// status line, redrawn in place, with done of total, the running items, elapsed time and an
// estimate of the time left. Elsewhere (a log file, CI): one line per finished item. Quiet:
// nothing. Thread-safe; the clock is injectable so that tests can drive it. Log lines written
// while a status line is up go through ProgressLogging, so that the two never share a line.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace spdlog {
class logger;
namespace sinks {
class sink;
}
}  // namespace spdlog

namespace abslam {

enum class ProgressStyle { kTerminal, kLines, kQuiet };

// kTerminal when `stream` is a terminal, else kLines; kQuiet when `quiet`.
ProgressStyle DetectProgressStyle(std::FILE* stream, bool quiet);

struct ProgressOptions {
  ProgressStyle style = ProgressStyle::kLines;
  std::string unit = "jobs";      // "jobs", "frames"
  int width = 100;                // terminal line width (the status line is cut to it)
  double min_redraw_s = 0.1;      // terminal: at most this often, except on Done
  std::function<double()> clock;  // seconds; default: steady clock
};

// "1 h 02 min", "3 min 05 s", "12.3 s".
std::string FormatDuration(double seconds);

class Progress {
 public:
  // `sink` receives the text to write (default: stderr, flushed).
  Progress(int total, ProgressOptions options,
           std::function<void(const std::string&)> sink = nullptr);
  ~Progress();  // ends the status line

  void Start(const std::string& item);
  // `line`: the text of the finished item, printed as it is in kLines style.
  void Done(const std::string& item, const std::string& line);
  // The item stops running without counting as done (e.g. a sequence generated for jobs).
  void Finish(const std::string& item);
  // Absolute count without items (frames of a run); redraws when due.
  void SetDone(int done);
  // Runs `write` (text to the terminal by other means, e.g. a log line) with the status line
  // cleared, and draws the status line again after it. Other styles: runs `write` only.
  void WriteAbove(const std::function<void()>& write);
  ProgressStyle style() const { return options_.style; }

  int done() const;
  // The status line as drawn now (for tests).
  std::string StatusLine() const;

 private:
  std::string StatusLineLocked() const;
  void Redraw(bool force);
  double Now() const;

  int total_;
  ProgressOptions options_;
  std::function<void(const std::string&)> sink_;
  mutable std::mutex mu_;
  int done_ = 0;
  std::vector<std::string> running_;
  double start_s_ = 0, last_draw_s_ = -1e9;
  bool drawn_ = false;
};

// While it lives, the log lines of `logger` (default: spdlog's default logger) are written
// through progress->WriteAbove when the progress draws a terminal status line; its sinks are
// restored on destruction. Nothing changes in the other styles. Install it while no other
// thread logs (the sinks are swapped unguarded).
class ProgressLogging {
 public:
  explicit ProgressLogging(Progress* progress, std::shared_ptr<spdlog::logger> logger = nullptr);
  ~ProgressLogging();
  ProgressLogging(const ProgressLogging&) = delete;
  ProgressLogging& operator=(const ProgressLogging&) = delete;

 private:
  std::shared_ptr<spdlog::logger> logger_;  // null when nothing was swapped
  std::vector<std::shared_ptr<spdlog::sinks::sink>> saved_;
};

}  // namespace abslam
