// The progress display: the terminal status line (done of total, running item, elapsed, time
// left), one line per finished item elsewhere, nothing when quiet; a driven clock.
#include "tools/suite/progress.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <mutex>
#include <string>

namespace abslam {
namespace {

struct Harness {
  double now = 0;
  std::string out;
  Progress Make(int total, ProgressStyle style, const std::string& unit = "jobs") {
    ProgressOptions o;
    o.style = style;
    o.unit = unit;
    o.min_redraw_s = 0.5;
    o.clock = [this] { return now; };
    return Progress(total, o, [this](const std::string& text) { out += text; });
  }
};

TEST(Progress, TerminalLineShowsDoneTotalRunningElapsedAndTimeLeft) {
  Harness h;
  {
    Progress p = h.Make(4, ProgressStyle::kTerminal);
    p.Start("bumpy-day__ab");
    EXPECT_EQ(p.StatusLine(), "[0/4 jobs, 0 %] elapsed 0.0 s | running: bumpy-day__ab");
    h.now = 10;
    p.Start("bumpy-day__orb");
    p.Done("bumpy-day__ab", "[1/4] bumpy-day__ab: completion 1.000");
    // 10 s for one job: 30 s for the three left.
    EXPECT_EQ(p.StatusLine(),
              "[1/4 jobs, 25 %] elapsed 10.0 s, ~30.0 s left | running: bumpy-day__orb");
    // The finished line scrolls above the status line, which is redrawn after it.
    EXPECT_NE(h.out.find("\r\x1b[2K[1/4] bumpy-day__ab: completion 1.000\n\r\x1b[2K[1/4 jobs"),
              std::string::npos);
    // A started item is drawn at once; other redraws at most one per min_redraw_s.
    size_t before = h.out.size();
    h.now = 10.1;
    p.Start("x");
    EXPECT_GT(h.out.size(), before);
    before = h.out.size();
    h.now = 10.2;
    p.Finish("x");
    EXPECT_EQ(h.out.size(), before);
    h.now = 11;
    p.Finish("y");
    EXPECT_GT(h.out.size(), before);
  }
  // The destructor clears the status line.
  EXPECT_EQ(h.out.substr(h.out.size() - 5), "\r\x1b[2K");
}

TEST(Progress, LinesStylePrintsOneLinePerFinishedItemAndQuietNothing) {
  Harness h;
  {
    Progress p = h.Make(2, ProgressStyle::kLines);
    p.Start("a");
    p.Done("a", "[1/2] a: ok");
    p.SetDone(2);
  }
  EXPECT_EQ(h.out, "[1/2] a: ok\n");
  Harness q;
  {
    Progress p = q.Make(2, ProgressStyle::kQuiet);
    p.Start("a");
    p.Done("a", "[1/2] a: ok");
  }
  EXPECT_EQ(q.out, "");
}

TEST(Progress, FramesAndDurations) {
  Harness h;
  Progress p = h.Make(300, ProgressStyle::kTerminal, "frames");
  h.now = 5;
  p.SetDone(100);
  EXPECT_EQ(p.StatusLine(), "[100/300 frames, 33 %] elapsed 5.0 s, ~10.0 s left");
  p.SetDone(1000);  // clamped to the total
  EXPECT_EQ(p.done(), 300);
  EXPECT_EQ(FormatDuration(125), "2 min 05 s");
  EXPECT_EQ(FormatDuration(3 * 3600 + 120), "3 h 02 min");
  EXPECT_EQ(FormatDuration(-1), "?");
  EXPECT_EQ(DetectProgressStyle(stderr, true), ProgressStyle::kQuiet);
  std::FILE* file = std::tmpfile();
  EXPECT_EQ(DetectProgressStyle(file, false), ProgressStyle::kLines);
  std::fclose(file);
}

// A log sink that appends its formatted lines to the same text as the progress display.
class AppendSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit AppendSink(std::string* out) : out_(out) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t line;
    formatter_->format(msg, line);
    out_->append(line.data(), line.size());
  }
  void flush_() override {}

 private:
  std::string* out_;
};

TEST(ProgressLogging, LogLinesScrollAboveTheTerminalStatusLine) {
  Harness h;
  auto logger =
      std::make_shared<spdlog::logger>("progress-test", std::make_shared<AppendSink>(&h.out));
  logger->set_pattern("[%l] %v");
  {
    Progress p = h.Make(10, ProgressStyle::kTerminal, "frames");
    h.now = 2;
    p.SetDone(4);
    {
      const ProgressLogging logging(&p, logger);
      logger->info("relocalised at frame {}", 4);
    }
    // The status line is cleared, the log line has a line of its own, the status line is back.
    EXPECT_NE(h.out.find("left\r\x1b[2K[info] relocalised at frame 4\n\r\x1b[2K[4/10 frames"),
              std::string::npos)
        << h.out;
    // Once the logging is gone, the logger writes on its own again.
    const size_t before = h.out.size();
    logger->info("after");
    EXPECT_EQ(h.out.substr(before), "[info] after\n");
  }
  // Other styles: the logger's sinks are left alone.
  Harness lines;
  Progress p = lines.Make(10, ProgressStyle::kLines);
  const auto sinks = logger->sinks();
  {
    const ProgressLogging logging(&p, logger);
    EXPECT_EQ(logger->sinks(), sinks);
  }
}

}  // namespace
}  // namespace abslam
