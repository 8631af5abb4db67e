// Fault injection into copies of the real KITTI clip: dropped frames, repeated frames,
// swapped timestamps, an all-black frame, a sudden exposure jump, a corrupt PNG and a truncated
// final image. `abslam run` must finish (exit 0) in both modes, record a state for every input
// frame, and be tracking again (ok or relocalized, in the same or a new map) within 1 s of the
// first clean frame after the fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/tools/badinput/cli_run.h"
#include "tests/tools/faults/stats_util.h"

namespace {

namespace fs = std::filesystem;
using namespace abslam::testing_cli;

constexpr int kFrames = 45;       // KITTI frames 0..44, about 4.6 s
constexpr int kFault = 25;        // first faulty frame, about 2.6 s in (tracking is established)
constexpr double kResumeS = 1.0;  // tracking again within 1 s of clean frames

std::string Png(int i) {
  std::ostringstream s;
  s << std::setw(6) << std::setfill('0') << i << ".png";
  return s.str();
}

std::vector<std::string> ReadLines(const fs::path& p) {
  std::vector<std::string> v;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) v.push_back(l);
  }
  return v;
}

void WriteLines(const fs::path& p, const std::vector<std::string>& lines) {
  std::ofstream out(p);
  for (const auto& l : lines) out << l << "\n";
}

struct Fault {
  std::string name;
  // Applies the fault to a KITTI folder; returns the index (in the faulty folder's times.txt)
  // of the first clean frame after the fault, or -1 when no clean frame follows.
  int (*apply)(const fs::path& seq);
  size_t missing_rows_allowed = 0;  // a reader may drop an out-of-order frame
  const char* warning = nullptr;    // must be logged (the fault is reported, not hidden)
};

int DropFrames(const fs::path& seq) {  // frames 25..29 vanish: a 0.5 s gap
  std::vector<std::string> times = ReadLines(seq / "times.txt");
  const int n = static_cast<int>(times.size());
  for (int i = kFault; i + 5 < n; ++i) {
    fs::rename(seq / "image_0" / Png(i + 5), seq / "image_0" / Png(i));
  }
  for (int i = n - 5; i < n; ++i) fs::remove(seq / "image_0" / Png(i));
  times.erase(times.begin() + kFault, times.begin() + kFault + 5);
  WriteLines(seq / "times.txt", times);
  return kFault;
}

int RepeatFrames(const fs::path& seq) {  // the camera freezes: frame 25 again at 26, 27, 28
  for (int i = kFault + 1; i <= kFault + 3; ++i) {
    fs::copy_file(seq / "image_0" / Png(kFault), seq / "image_0" / Png(i),
                  fs::copy_options::overwrite_existing);
  }
  return kFault + 4;
}

int SwapTimestamps(const fs::path& seq) {  // lines 25 and 26 of times.txt swapped
  std::vector<std::string> times = ReadLines(seq / "times.txt");
  std::swap(times[kFault], times[kFault + 1]);
  WriteLines(seq / "times.txt", times);
  return kFault + 2;
}

int BlackFrame(const fs::path& seq) {
  const cv::Mat image = cv::imread((seq / "image_0" / Png(kFault)).string(), cv::IMREAD_UNCHANGED);
  cv::imwrite((seq / "image_0" / Png(kFault)).string(), cv::Mat::zeros(image.size(), image.type()));
  return kFault + 1;
}

int ExposureJump(const fs::path& seq) {  // from frame 25 on, 2.2 x brighter (saturating)
  for (int i = kFault; i < kFrames; ++i) {
    const fs::path p = seq / "image_0" / Png(i);
    cv::Mat image = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
    image.convertTo(image, -1, 2.2, 10.0);
    cv::imwrite(p.string(), image);
  }
  return kFault;
}

int CorruptPng(const fs::path& seq) {  // a PNG signature, then noise
  std::string bytes = ReadAll(seq / "image_0" / Png(kFault));
  for (size_t i = 64; i < bytes.size(); i += 7) bytes[i] = static_cast<char>(bytes[i] ^ 0x5A);
  std::ofstream(seq / "image_0" / Png(kFault), std::ios::binary | std::ios::trunc) << bytes;
  return kFault + 1;
}

int TruncatedFinalImage(const fs::path& seq) {
  const fs::path p = seq / "image_0" / Png(kFrames - 1);
  const std::string bytes = ReadAll(p);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() * 2 / 5);
  return -1;
}

struct Param {
  Fault fault;
  std::string mode;
};

std::ostream& operator<<(std::ostream& os, const Param& p) {
  return os << p.fault.name << "_" << p.mode;
}

class Faults : public ::testing::TestWithParam<Param> {};

TEST_P(Faults, RunKeepsGoingRecordsStatesAndResumesWithinOneSecond) {
  const Param& p = GetParam();
  const fs::path dir = FreshDir("faults-" + p.fault.name + "-" + p.mode);
  const fs::path seq = dir / "seq";
  CopyKittiSlice(seq, 0, kFrames);
  const int clean = p.fault.apply(seq);
  const std::vector<std::string> times = ReadLines(seq / "times.txt");
  const CliResult r =
      RunAbslam({"run", seq.string(), "--mode", p.mode, "--deterministic", "--quiet", "-o",
                 (dir / "traj.txt").string(), "--stats", (dir / "stats.csv").string()},
                dir, 600.0);
  ASSERT_TRUE(r.exited) << r.Describe();
  ASSERT_EQ(r.code, 0) << "run stopped on the fault: " << r.Describe();
  EXPECT_TRUE(fs::exists(dir / "traj.txt"));
  if (p.fault.warning != nullptr) {
    EXPECT_NE((r.err + r.out).find(p.fault.warning), std::string::npos) << r.Describe();
  }
  const std::vector<StatsRow> rows = ReadStats((dir / "stats.csv").string());
  // One row per input frame: a skipped (unreadable, out-of-order) frame is recorded, not dropped.
  EXPECT_GE(rows.size() + p.fault.missing_rows_allowed, times.size())
      << "STATS.csv must have a row per frame of times.txt";
  EXPECT_LE(rows.size(), times.size());
  for (const StatsRow& row : rows) {
    EXPECT_TRUE(row.state == "init" || row.state == "ok" || row.state == "lost" ||
                row.state == "relocalized")
        << row.line;
  }
  ASSERT_GE(rows.size(), static_cast<size_t>(kFault));
  // The clean part before the fault is tracked, otherwise the fault proves nothing.
  const bool tracked_before = std::any_of(rows.begin() + kFault - 5, rows.begin() + kFault,
                                          [](const StatsRow& row) { return Tracked(row.state); });
  ASSERT_TRUE(tracked_before)
      << "the clean clip is not tracked before the fault (the 5 frames before it)";
  if (clean < 0) return;
  const double t_clean = std::stod(times[size_t(clean)]);
  double first_tracked = -1.0;
  for (const StatsRow& row : rows) {
    if (row.timestamp_s + 1e-6 >= t_clean && Tracked(row.state)) {
      first_tracked = row.timestamp_s;
      break;
    }
  }
  ASSERT_GE(first_tracked, 0.0) << "tracking never resumed after the fault (clean from " << t_clean
                                << " s)";
  EXPECT_LE(first_tracked - t_clean, kResumeS + 1e-6)
      << "tracking resumed " << first_tracked - t_clean << " s after the first clean frame";
  fs::remove_all(dir);
}

std::vector<Param> Params() {
  const std::vector<Fault> faults = {{"dropped_frames", DropFrames},
                                     {"repeated_frames", RepeatFrames},
                                     // The reader skips the isolated out-of-order
                                     // row (slam/io OpenSequence): one row fewer.
                                     {"swapped_timestamps", SwapTimestamps, 1,
                                      "times.txt:27: timestamp 2.593620000 s is not after"},
                                     {"black_frame", BlackFrame},
                                     {"exposure_jump", ExposureJump},
                                     {"corrupt_png", CorruptPng},
                                     {"truncated_final_image", TruncatedFinalImage}};
  std::vector<Param> params;
  for (const auto& f : faults) {
    for (const char* mode : {"ab", "orb"}) params.push_back({f, mode});
  }
  return params;
}

INSTANTIATE_TEST_SUITE_P(Kitti, Faults, ::testing::ValuesIn(Params()), [](const auto& info) {
  return info.param.fault.name + "_" + info.param.mode;
});

}  // namespace
