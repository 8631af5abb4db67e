#include "tools/suite/progress.h"

#include <spdlog/sinks/sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace abslam {

ProgressStyle DetectProgressStyle(std::FILE* stream, bool quiet) {
  if (quiet) return ProgressStyle::kQuiet;
  return ::isatty(::fileno(stream)) ? ProgressStyle::kTerminal : ProgressStyle::kLines;
}

std::string FormatDuration(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) {
    std::snprintf(buf, sizeof(buf), "%.1f s", s);
  } else if (s < 3600) {
    const int t = static_cast<int>(s + 0.5);
    std::snprintf(buf, sizeof(buf), "%d min %02d s", t / 60, t % 60);
  } else {
    const int t = static_cast<int>(s / 60 + 0.5);
    std::snprintf(buf, sizeof(buf), "%d h %02d min", t / 60, t % 60);
  }
  return buf;
}

Progress::Progress(int total, ProgressOptions options, std::function<void(const std::string&)> sink)
    : total_(std::max(0, total)), options_(std::move(options)), sink_(std::move(sink)) {
  if (!options_.clock) {
    const auto t0 = std::chrono::steady_clock::now();
    options_.clock = [t0] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
  }
  if (!sink_) {
    sink_ = [](const std::string& text) {
      std::fputs(text.c_str(), stderr);
      std::fflush(stderr);
    };
  }
  start_s_ = Now();
}

Progress::~Progress() {
  std::lock_guard<std::mutex> lock(mu_);
  if (options_.style == ProgressStyle::kTerminal && drawn_) sink_("\r\x1b[2K");
}

double Progress::Now() const { return options_.clock(); }

int Progress::done() const {
  std::lock_guard<std::mutex> lock(mu_);
  return done_;
}

void Progress::Start(const std::string& item) {
  std::lock_guard<std::mutex> lock(mu_);
  running_.push_back(item);
  Redraw(true);  // rare (once per job), and the line should name it at once
}

void Progress::Done(const std::string& item, const std::string& line) {
  std::lock_guard<std::mutex> lock(mu_);
  ++done_;
  const auto it = std::find(running_.begin(), running_.end(), item);
  if (it != running_.end()) running_.erase(it);
  if (options_.style == ProgressStyle::kLines) {
    sink_(line + "\n");
  } else if (options_.style == ProgressStyle::kTerminal) {
    // The finished line scrolls up above the status line.
    sink_("\r\x1b[2K" + line + "\n");
    drawn_ = false;
    Redraw(true);
  }
}

void Progress::Finish(const std::string& item) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = std::find(running_.begin(), running_.end(), item);
  if (it != running_.end()) running_.erase(it);
  Redraw(false);
}

void Progress::SetDone(int done) {
  std::lock_guard<std::mutex> lock(mu_);
  done_ = std::clamp(done, 0, total_ > 0 ? total_ : done);
  Redraw(false);
}

void Progress::WriteAbove(const std::function<void()>& write) {
  std::lock_guard<std::mutex> lock(mu_);
  if (options_.style != ProgressStyle::kTerminal) {
    write();
    return;
  }
  if (drawn_) sink_("\r\x1b[2K");
  drawn_ = false;
  write();
  Redraw(true);
}

std::string Progress::StatusLine() const {
  std::lock_guard<std::mutex> lock(mu_);
  return StatusLineLocked();
}

std::string Progress::StatusLineLocked() const {
  const double elapsed = Now() - start_s_;
  char buf[160];
  const double pct = total_ > 0 ? 100.0 * done_ / total_ : 0.0;
  std::snprintf(buf, sizeof(buf), "[%d/%d %s, %.0f %%] elapsed %s", done_, total_,
                options_.unit.c_str(), pct, FormatDuration(elapsed).c_str());
  std::string line = buf;
  if (done_ > 0 && done_ < total_) {
    line += ", ~" + FormatDuration(elapsed / done_ * (total_ - done_)) + " left";
  }
  if (!running_.empty()) {
    line += " | running: " + running_.front();
    if (running_.size() > 1) line += " +" + std::to_string(running_.size() - 1);
  }
  if (static_cast<int>(line.size()) > options_.width && options_.width > 3) {
    line = line.substr(0, options_.width - 3) + "...";
  }
  return line;
}

void Progress::Redraw(bool force) {
  if (options_.style != ProgressStyle::kTerminal) return;
  const double now = Now();
  if (!force && now - last_draw_s_ < options_.min_redraw_s) return;
  last_draw_s_ = now;
  sink_("\r\x1b[2K" + StatusLineLocked());
  drawn_ = true;
}

namespace {

// Hands each message to the logger's own sinks (their formats and colours unchanged), with the
// status line out of the way.
class WriteAboveSink : public spdlog::sinks::sink {
 public:
  WriteAboveSink(Progress* progress, std::vector<spdlog::sink_ptr> sinks)
      : progress_(progress), sinks_(std::move(sinks)) {}
  void log(const spdlog::details::log_msg& msg) override {
    progress_->WriteAbove([&] {
      for (const auto& s : sinks_) {
        if (s->should_log(msg.level)) {
          s->log(msg);
          s->flush();
        }
      }
    });
  }
  void flush() override {
    for (const auto& s : sinks_) s->flush();
  }
  void set_pattern(const std::string& pattern) override {
    for (const auto& s : sinks_) s->set_pattern(pattern);
  }
  void set_formatter(std::unique_ptr<spdlog::formatter> formatter) override {
    for (const auto& s : sinks_) s->set_formatter(formatter->clone());
  }

 private:
  Progress* progress_;
  std::vector<spdlog::sink_ptr> sinks_;
};

}  // namespace

ProgressLogging::ProgressLogging(Progress* progress, std::shared_ptr<spdlog::logger> logger) {
  if (progress == nullptr || progress->style() != ProgressStyle::kTerminal) return;
  logger_ = logger ? std::move(logger) : spdlog::default_logger();
  saved_ = logger_->sinks();
  logger_->sinks() = {std::make_shared<WriteAboveSink>(progress, saved_)};
}

ProgressLogging::~ProgressLogging() {
  if (logger_) logger_->sinks() = saved_;
}

}  // namespace abslam
