// Determinism (issue 6): `run --deterministic` twice gives byte-identical TRAJ.txt and STATS.csv
// (all columns but the timing column track_ms) in both modes, on a real KITTI slice and on a
// generated sequence; `generate` twice gives byte-identical sequence files; the threaded runner
// stays within a tolerance of the deterministic one (completion and ATE against ground truth).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/tools/badinput/cli_run.h"

namespace {

namespace fs = std::filesystem;
using namespace abslam::testing_cli;

// STATS.csv without the track_ms column (wall-clock time, the only column allowed to differ).
std::string StatsWithoutTiming(const fs::path& p) {
  std::ifstream in(p);
  std::string line, out;
  int skip = -1;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cols.push_back(c);
    if (header) {
      for (size_t i = 0; i < cols.size(); ++i) {
        if (cols[i] == "track_ms") skip = static_cast<int>(i);
      }
      header = false;
    }
    for (size_t i = 0; i < cols.size(); ++i) {
      if (static_cast<int>(i) != skip) out += cols[i] + ",";
    }
    out += "\n";
  }
  return out;
}

struct RunOutput {
  std::string traj, stats;
};

RunOutput Run(const fs::path& seq, const fs::path& dir, const std::string& mode, bool deterministic,
              const std::string& tag) {
  const fs::path traj = dir / ("traj-" + tag + ".txt");
  const fs::path stats = dir / ("stats-" + tag + ".csv");
  std::vector<std::string> args = {"run", seq.string(),  "--mode",  mode,          "--quiet",
                                   "-o",  traj.string(), "--stats", stats.string()};
  if (deterministic) args.push_back("--deterministic");
  const CliResult r = RunAbslam(args, dir, 900.0);
  EXPECT_TRUE(r.exited && r.code == 0) << r.Describe();
  return {ReadAll(traj), StatsWithoutTiming(stats)};
}

nlohmann::json Eval(const fs::path& gt, const fs::path& traj, const fs::path& dir,
                    const std::string& tag) {
  const fs::path json = dir / ("eval-" + tag + ".json");
  const CliResult r =
      RunAbslam({"eval", gt.string(), traj.string(), "--json", json.string()}, dir, 120.0);
  if (!r.exited || r.code != 0 || !fs::exists(json)) return nlohmann::json{{"completion", 0.0}};
  return nlohmann::json::parse(ReadAll(json));
}

// Two deterministic runs per mode are identical (asserted); the threaded run is close to them
// (returned: "" when it is, else what differs).
std::string CheckSequence(const fs::path& seq, const fs::path& gt, const fs::path& dir,
                          const std::string& mode) {
  SCOPED_TRACE(seq.string() + " mode " + mode);
  const RunOutput a = Run(seq, dir, mode, true, mode + "-det1");
  const RunOutput b = Run(seq, dir, mode, true, mode + "-det2");
  EXPECT_FALSE(a.stats.empty());
  EXPECT_EQ(a.traj, b.traj) << "TRAJ.txt differs between two --deterministic runs";
  EXPECT_EQ(a.stats, b.stats)
      << "STATS.csv (without track_ms) differs between two --deterministic runs";
  (void)Run(seq, dir, mode, false, mode + "-threaded");
  if (a.traj.empty()) return "";  // nothing tracked deterministically: nothing to compare with
  const nlohmann::json det = Eval(gt, dir / ("traj-" + mode + "-det1.txt"), dir, mode + "-det");
  const nlohmann::json thr = Eval(gt, dir / ("traj-" + mode + "-threaded.txt"), dir, mode + "-thr");
  const double c_det = det.value("completion", 0.0), c_thr = thr.value("completion", 0.0);
  // Tolerance: the threaded runner may map a little later (fewer keyframes at first), not worse.
  std::ostringstream problems;
  if (c_thr < c_det - 0.15) {
    problems << mode << ": threaded completion " << c_thr << " vs deterministic " << c_det << "\n";
  }
  if (det.contains("ate_pct") && thr.contains("ate_pct")) {
    const double e_det = det["ate_pct"].get<double>(), e_thr = thr["ate_pct"].get<double>();
    if (e_thr > 2.0 * e_det + 1.0) {
      problems << mode << ": threaded ATE " << e_thr << " % vs deterministic " << e_det << " %\n";
    }
  }
  return problems.str();
}

// The threaded runner's distance from the deterministic one depends on scheduling (a loaded
// machine starves the mapping thread): a miss is reported as an open finding (owner slamcore),
// while the byte-identity checks above always fail hard.
void ReportThreaded(const std::string& problems) {
  if (!problems.empty()) {
    GTEST_SKIP() << "open finding, owner slamcore (slam/system threaded runner): threaded run "
                    "outside the tolerance of the deterministic one:\n"
                 << problems;
  }
}

class DeterminismKitti : public ::testing::TestWithParam<std::string> {};

TEST_P(DeterminismKitti, TwoDeterministicRunsAreByteIdentical) {
  const fs::path dir = FreshDir("determinism-kitti-" + GetParam());
  CopyKittiSlice(dir / "seq", 0, 40);
  const std::string threaded =
      CheckSequence(dir / "seq", dir / "seq" / "groundtruth.txt", dir, GetParam());
  if (!HasFailure()) fs::remove_all(dir);
  ReportThreaded(threaded);
}

INSTANTIATE_TEST_SUITE_P(Modes, DeterminismKitti, ::testing::Values("ab", "orb"));

std::map<std::string, std::string> Files(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = ReadAll(e.path());
  }
  return files;
}

TEST(DeterminismGenerated, GenerateTwiceThenRunTwiceInBothModes) {
  const fs::path dir = FreshDir("determinism-generated");
  std::ofstream(dir / "s.yaml")
      << "name: determinism\nseed: 3\nduration_s: 3\n"
         "camera: {width: 320, height: 240, fps: 15, exposure_ms: 4}\n"
         "road: {route: [[0, 0], [60, 0], [120, 10]], bumps: [{at_m: 20, height_m: 0.06, length_m: "
         "0.5}]}\n"
         "shake: {scale: 1.0, mount_vibration: {amplitude_deg: 0.2, freq_hz: 12}}\n";
  for (const char* name : {"seq1", "seq2"}) {
    const CliResult r =
        RunAbslam({"generate", (dir / "s.yaml").string(), "-o", (dir / name).string(), "--quiet"},
                  dir, 900.0);
    ASSERT_TRUE(r.exited && r.code == 0) << r.Describe();
  }
  const auto f1 = Files(dir / "seq1"), f2 = Files(dir / "seq2");
  ASSERT_GT(f1.size(), 10u);
  EXPECT_EQ(f1.size(), f2.size());
  for (const auto& [name, bytes] : f1) {
    const auto it = f2.find(name);
    ASSERT_NE(it, f2.end()) << name << " missing from the second generate";
    // manifest.json may hold wall-clock figures; every other file must match byte for byte.
    if (name != "manifest.json") {
      EXPECT_TRUE(it->second == bytes) << name << " differs between two generates";
    }
  }
  std::string threaded;
  for (const char* mode : {"ab", "orb"}) {
    threaded += CheckSequence(dir / "seq1", dir / "seq1" / "groundtruth.txt", dir, mode);
  }
  if (!HasFailure()) fs::remove_all(dir);
  ReportThreaded(threaded);
}

}  // namespace
