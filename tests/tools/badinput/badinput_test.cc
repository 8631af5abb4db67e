// The bad-input matrix: every subcommand with missing, empty, truncated, binary-garbage,
// wrong-type and huge inputs and with unwritable outputs. Each case must exit 2 (not by a signal,
// not 3 = internal error) with a short message on stderr that names the problem (the file, key or
// flag), and must leave nothing behind: its working folder and the inputs folder are unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tests/common/real_data.h"
#include "tests/tools/badinput/cli_run.h"

namespace {

namespace fs = std::filesystem;
using abslam::testing_cli::CliResult;
using abslam::testing_cli::Listing;
using abslam::testing_cli::RunAbslam;

constexpr size_t kHugeBytes = size_t(48) << 20;  // one 48 MiB line without a newline

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string Garbage(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xFF);
  return s;
}

const char* kScenario = R"(name: badinput-ok
duration_s: 0.3
camera: {width: 64, height: 48, fps: 10, exposure_ms: 0}
road: {route: [[0, 0], [50, 0]], bumps: []}
)";

// The inputs made from the real KITTI clip; the cases that read one skip without it.
const std::vector<std::string> kClipInputs = {
    "kitti3",          "kitti30",           "gt.txt",         "trunc_gt.txt",
    "seq_trunc_calib", "seq_garbage_times", "seq_huge_times", "seq_empty_times"};

bool ReadsClipInput(const std::vector<std::string>& args) {
  return std::any_of(args.begin(), args.end(), [](const std::string& a) {
    return std::any_of(kClipInputs.begin(), kClipInputs.end(), [&](const std::string& name) {
      return a == "@/" + name || a.rfind("@/" + name + "/", 0) == 0;
    });
  });
}

// Builds the shared inputs once per build tree (ctest runs every case in its own process):
// written under a temporary name and renamed, so concurrent cases never see half of it.
fs::path Inputs() {
  static const fs::path dir = [] {
    const fs::path final_dir = fs::path(ABSLAM_BINARY_DIR) / (abslam::testing_data::HaveKittiClip()
                                                                  ? "badinput-inputs-v3"
                                                                  : "badinput-inputs-v3-noclip");
    if (fs::exists(final_dir / "complete")) return final_dir;
    const fs::path tmp = final_dir.string() + ".tmp-" + std::to_string(::getpid());
    fs::remove_all(tmp);
    const std::string huge(kHugeBytes, 'A');
    const std::string garbage = Garbage(4096, 7);
    Write(tmp / "scenario.yaml", kScenario);
    Write(tmp / "empty.txt", "");
    Write(tmp / "huge.txt", huge);
    Write(tmp / "garbage.bin", garbage);
    fs::create_directories(tmp / "a_folder");
    fs::create_directories(tmp / "empty_folder");
    Write(tmp / "trunc_scenario.yaml", "name: trunc\nroad:\n  route: [[0, 0], [20");
    Write(tmp / "wrongtype_scenario.yaml", "name: wrongtype\nduration_s: [1, 2]\n");
    Write(tmp / "wrongtype_gt.txt", "0.0 zero 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n");
    // Made from the real clip (kClipInputs), when it is there.
    if (abslam::testing_data::HaveKittiClip()) {
      // TUM trajectories: the first 30 KITTI poses; a truncated copy; a wrong-typed one.
      abslam::testing_cli::CopyKittiSlice(tmp / "kitti3", 0, 3);
      abslam::testing_cli::CopyKittiSlice(tmp / "kitti30", 0, 30);
      const std::string gt = abslam::testing_cli::ReadAll(tmp / "kitti30" / "groundtruth.txt");
      Write(tmp / "gt.txt", gt);
      Write(tmp / "trunc_gt.txt", gt.substr(0, gt.size() / 2 + 7));
      // Sequences: KITTI layout with a bad part each.
      auto kitti_with = [&](const std::string& name, const std::string& file,
                            const std::string& text) {
        abslam::testing_cli::CopyKittiSlice(tmp / name, 0, 3);
        Write(tmp / name / file, text);
      };
      kitti_with("seq_trunc_calib", "calib.txt", "P0: 7.070912e+02 0.0 6.0");
      kitti_with("seq_garbage_times", "times.txt", garbage);
      kitti_with("seq_huge_times", "times.txt", huge);
      kitti_with("seq_empty_times", "times.txt", "");
    }
    Write(tmp / "settings_wrongtype.yaml", "%YAML:1.0\nCamera.fx: \"abc\"\nCamera.fy: 700\n");
    Write(tmp / "settings_trunc.yaml", "%YAML:1.0\nCamera.fx: 700\nCamera.fy: [1, 2");
    // suite merge shard folders.
    Write(tmp / "shard_garbage" / "results.json", garbage);
    Write(tmp / "shard_trunc" / "results.json", "{\"results\": [{\"job_id\": \"a\", \"scen");
    Write(tmp / "shard_wrongtype" / "results.json", "{\"results\": 5}");
    Write(tmp / "shard_wrongtype_record" / "results.json",
          "{\"results\": [{\"job_id\": 3, \"scenario\": [1], \"mode\": {}}], \"modes\": [1]}");
    Write(tmp / "shard_huge" / "results.json", huge);
    Write(tmp / "shard_empty" / "results.json", "");
    Write(tmp / "shard_wrongtype_fields" / "results.json",
          "{\"results\": [{\"job_id\": \"a\", \"scenario\": \"s\", \"mode\": \"ab\", "
          "\"error\": 5}]}");
    Write(tmp / "shard_ok" / "results.json", "{\"results\": []}");
    Write(tmp / "baseline_wrongtype.json",
          "{\"abslam_baseline\": 1, \"runs\": [{\"scenario\": \"a\", \"mode\": \"ab\", "
          "\"completion\": \"high\", \"ate_pct\": 1, \"rpe\": 1}]}");
    Write(tmp / "baseline_overflow.json", "{\"abslam_baseline\": 1e4002, \"runs\": []}");
    Write(tmp / "complete", "");
    std::error_code ec;
    fs::rename(tmp, final_dir, ec);
    if (ec) fs::remove_all(tmp);  // another case made it first
    return final_dir;
  }();
  return dir;
}

struct Case {
  std::string name;
  std::vector<std::string> args;    // "@/x" = Inputs()/x, "%/x" = the case folder/x
  std::vector<std::string> tokens;  // the message must contain one of them
  double timeout_s = 60.0;
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

std::vector<Case> Cases() {
  const std::string in = "@/";
  const std::string out = "%/";
  const std::string unwritable =
      "%/plainfile/sub/";  // below a regular file: ENOTDIR, even for root
  std::vector<Case> c;
  // generate SCENARIO -o SEQ
  const std::vector<std::string> gen_tail = {"-o", out + "seq", "--quiet", "--placeholder-images"};
  auto gen = [&](const std::string& name, const std::string& scenario,
                 std::vector<std::string> tokens) {
    std::vector<std::string> args = {"generate", scenario};
    args.insert(args.end(), gen_tail.begin(), gen_tail.end());
    c.push_back({"generate_" + name, args, tokens});
  };
  gen("missing", in + "nope.yaml", {"nope.yaml"});
  gen("empty", in + "empty.txt", {"empty.txt"});
  gen("truncated", in + "trunc_scenario.yaml", {"trunc_scenario.yaml"});
  gen("garbage", in + "garbage.bin", {"garbage.bin"});
  gen("wrongtype", in + "wrongtype_scenario.yaml", {"duration_s"});
  gen("folder", in + "a_folder", {"a_folder"});
  gen("huge", in + "huge.txt", {"huge.txt"});
  c.push_back({"generate_unwritable",
               {"generate", in + "scenario.yaml", "-o", unwritable + "seq", "--quiet",
                "--placeholder-images"},
               {"plainfile", "seq"}});
  c.push_back({"generate_badflag",
               {"generate", in + "scenario.yaml", "-o", out + "seq", "--duration", "abc"},
               {"--duration", "duration"}});
  // run SEQ -o TRAJ --stats STATS [--settings FILE]
  auto run = [&](const std::string& name, const std::string& seq, std::vector<std::string> tokens,
                 std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        "run", seq, "-o", out + "traj.txt", "--stats", out + "stats.csv", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    c.push_back({"run_" + name, args, tokens, 120.0});
  };
  run("missing", in + "nope_seq", {"nope_seq"});
  run("empty", in + "empty_folder", {"empty_folder"});
  run("file", in + "garbage.bin", {"garbage.bin"});
  run("truncated", in + "seq_trunc_calib", {"calib.txt"});
  run("garbage", in + "seq_garbage_times", {"times.txt"});
  run("empty_index", in + "seq_empty_times", {"times.txt"});
  run("huge", in + "seq_huge_times", {"times.txt"});
  run("settings_missing", in + "kitti3", {"nope.yaml"}, {"--settings", in + "nope.yaml"});
  run("settings_empty", in + "kitti3", {"empty.txt"}, {"--settings", in + "empty.txt"});
  run("settings_garbage", in + "kitti3", {"garbage.bin"}, {"--settings", in + "garbage.bin"});
  run("settings_truncated", in + "kitti3", {"settings_trunc.yaml"},
      {"--settings", in + "settings_trunc.yaml"});
  run("settings_wrongtype", in + "kitti3", {"Camera.fx"},
      {"--settings", in + "settings_wrongtype.yaml"});
  run("settings_huge", in + "kitti3", {"huge.txt"}, {"--settings", in + "huge.txt"});
  run("settings_folder", in + "kitti3", {"a_folder"}, {"--settings", in + "a_folder"});
  run("badmode", in + "kitti3", {"--mode", "mode"}, {"--mode", "fast"});
  run("realtime_deterministic", in + "kitti3", {"--realtime", "--deterministic"},
      {"--realtime", "--deterministic"});
  c.push_back({"run_unwritable_traj",
               {"run", in + "kitti3", "-o", unwritable + "traj.txt", "--quiet"},
               {"plainfile", "traj.txt"},
               120.0});
  c.push_back({"run_unwritable_stats",
               {"run", in + "kitti3", "-o", out + "traj.txt", "--stats", unwritable + "stats.csv",
                "--quiet"},
               {"plainfile", "stats.csv"},
               120.0});
  c.push_back(
      {"run_stats_is_traj",
       {"run", in + "kitti3", "-o", out + "traj.txt", "--stats", out + "traj.txt", "--quiet"},
       {"--stats", "-o"},
       120.0});
  c.push_back({"run_traj_is_folder",
               {"run", in + "kitti3", "-o", out, "--stats", out + "stats.csv", "--quiet"},
               {"folder"},
               120.0});
  // eval GT EST [--json OUT] [--plot PNG]
  auto eval = [&](const std::string& name, const std::string& gt, const std::string& est,
                  std::vector<std::string> tokens, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"eval", gt, est, "--json", out + "r.json"};
    args.insert(args.end(), extra.begin(), extra.end());
    c.push_back({"eval_" + name, args, tokens});
  };
  eval("gt_missing", in + "nope.txt", in + "gt.txt", {"nope.txt"});
  eval("gt_empty", in + "empty.txt", in + "gt.txt", {"empty.txt"});
  eval("gt_truncated", in + "trunc_gt.txt", in + "gt.txt", {"trunc_gt.txt"});
  eval("gt_garbage", in + "garbage.bin", in + "gt.txt", {"garbage.bin"});
  eval("gt_wrongtype", in + "wrongtype_gt.txt", in + "gt.txt", {"wrongtype_gt.txt"});
  eval("gt_folder", in + "a_folder", in + "gt.txt", {"a_folder"});
  eval("gt_huge", in + "huge.txt", in + "gt.txt", {"huge.txt"});
  eval("est_missing", in + "gt.txt", in + "nope.txt", {"nope.txt"});
  eval("est_empty", in + "gt.txt", in + "empty.txt", {"empty.txt"});
  eval("est_garbage", in + "gt.txt", in + "garbage.bin", {"garbage.bin"});
  eval("est_huge", in + "gt.txt", in + "huge.txt", {"huge.txt"});
  eval("badalign", in + "gt.txt", in + "gt.txt", {"--align"}, {"--align", "affine"});
  eval("badsegments", in + "gt.txt", in + "gt.txt", {"--segments"}, {"--segments", "1"});
  c.push_back({"eval_unwritable_json",
               {"eval", in + "gt.txt", in + "gt.txt", "--json", unwritable + "r.json"},
               {"plainfile", "r.json"}});
  c.push_back({"eval_unwritable_plot",
               {"eval", in + "gt.txt", in + "gt.txt", "--plot", unwritable + "r.png"},
               {"plainfile", "r.png"}});
  // suite SCENARIO --report DIR; suite merge SHARD --report DIR
  auto suite = [&](const std::string& name, const std::string& input,
                   std::vector<std::string> tokens, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"suite",   input,         "--report", out + "report",
                                     "--cache", out + "cache", "-j",       "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    c.push_back({"suite_" + name, args, tokens, 180.0});
  };
  suite("missing", in + "nope.yaml", {"nope.yaml"});
  suite("empty", in + "empty.txt", {"empty.txt"});
  suite("empty_folder", in + "empty_folder", {"empty_folder"});
  suite("garbage", in + "garbage.bin", {"garbage.bin"});
  suite("truncated", in + "trunc_scenario.yaml", {"trunc_scenario.yaml"});
  suite("wrongtype", in + "wrongtype_scenario.yaml", {"duration_s"});
  suite("huge", in + "huge.txt", {"huge.txt"});
  suite("badmodes", in + "scenario.yaml", {"--modes", "fast"}, {"--modes", "fast"});
  suite("unwritable_report", in + "scenario.yaml", {"plainfile", "report"});
  c.back().args[3] = unwritable + "report";
  auto merge = [&](const std::string& name, const std::string& shard,
                   std::vector<std::string> tokens) {
    c.push_back({"merge_" + name, {"suite", "merge", shard, "--report", out + "merged"}, tokens});
  };
  merge("missing", in + "nope_shard", {"nope_shard"});
  merge("empty_folder", in + "empty_folder", {"empty_folder", "results.json"});
  merge("empty", in + "shard_empty", {"shard_empty"});
  merge("garbage", in + "shard_garbage", {"shard_garbage"});
  merge("truncated", in + "shard_trunc", {"shard_trunc"});
  merge("wrongtype", in + "shard_wrongtype", {"shard_wrongtype", "results"});
  merge("wrongtype_record", in + "shard_wrongtype_record",
        {"shard_wrongtype_record", "job_id", "scenario"});
  merge("huge", in + "shard_huge", {"shard_huge"});
  merge("wrongtype_fields", in + "shard_wrongtype_fields", {"shard_wrongtype_fields", "error"});
  c.push_back({"merge_baseline_wrongtype",
               {"suite", "merge", in + "shard_ok", "--report", out + "merged", "--baseline",
                in + "baseline_wrongtype.json"},
               {"runs[0].completion"}});
  c.push_back({"merge_baseline_overflow",
               {"suite", "merge", in + "shard_ok", "--report", out + "merged", "--baseline",
                in + "baseline_overflow.json"},
               {"baseline_overflow.json"}});
  c.push_back({"merge_unwritable_report",
               {"suite", "merge", in + "shard_ok", "--report", unwritable + "merged"},
               {"plainfile", "merged"}});
  merge("file", in + "garbage.bin", {"garbage.bin"});
  // stress INPUT --report DIR
  auto stress = [&](const std::string& name, const std::string& input,
                    std::vector<std::string> tokens, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"stress",  input,         "--report", out + "report",
                                     "--cache", out + "cache", "-j",       "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    c.push_back({"stress_" + name, args, tokens, 180.0});
  };
  stress("missing", in + "nope.yaml", {"nope.yaml"});
  stress("empty", in + "empty.txt", {"empty.txt"});
  stress("garbage", in + "garbage.bin", {"garbage.bin"});
  stress("wrongtype", in + "wrongtype_scenario.yaml", {"duration_s"});
  stress("huge", in + "huge.txt", {"huge.txt"});
  stress("empty_folder", in + "empty_folder", {"empty_folder"});
  stress("badamplitudes", in + "scenario.yaml", {"--amplitudes", "abc"}, {"--amplitudes", "0,abc"});
  // shake SEQ -o OUT --amp-deg A
  auto shake = [&](const std::string& name, const std::string& seq, std::vector<std::string> tokens,
                   std::string amp = "1", std::string o = "") {
    if (o.empty()) o = out + "shaken";
    c.push_back(
        {"shake_" + name, {"shake", seq, "-o", o, "--amp-deg", amp, "--quiet"}, tokens, 120.0});
  };
  shake("missing", in + "nope_seq", {"nope_seq"});
  shake("empty", in + "empty_folder", {"empty_folder"});
  shake("file", in + "garbage.bin", {"garbage.bin"});
  shake("garbage", in + "seq_garbage_times", {"times.txt"});
  shake("truncated", in + "seq_trunc_calib", {"calib.txt"});
  shake("huge", in + "seq_huge_times", {"times.txt"});
  shake("badamp", in + "kitti3", {"--amp-deg", "amp"}, "abc");
  shake("unwritable", in + "kitti3", {"plainfile", "shaken"}, "1", unwritable + "shaken");
  shake("exists", in + "kitti3", {"exists", "plainfile"}, "1", out + "plainfile");
  return c;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsTwoNamesTheProblemLeavesNothing) {
  const Case& c = GetParam();
  if (ReadsClipInput(c.args)) ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const fs::path inputs = Inputs();
  const fs::path dir = abslam::testing_cli::FreshDir("badinput-" + c.name);
  Write(dir / "plainfile", "a regular file where a folder is expected\n");
  std::vector<std::string> args;
  for (const std::string& a : c.args) {
    if (a.rfind("@/", 0) == 0) {
      args.push_back((inputs / a.substr(2)).string());
    } else if (a.rfind("%/", 0) == 0) {
      args.push_back((dir / a.substr(2)).string());
    } else {
      args.push_back(a);
    }
  }
  const auto inputs_before = Listing(inputs);
  const auto dir_before = Listing(dir);
  const CliResult r = RunAbslam(args, dir, c.timeout_s);
  std::string cmd = "abslam";
  for (const auto& a : args) cmd += " " + a;
  std::vector<std::string> problems;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) problems.push_back(what);
  };
  check(!r.timed_out, "timed out");
  check(r.exited, "died by signal " + std::to_string(r.signal));
  check(r.code == 2, "exit " + std::to_string(r.code) + ", expected 2");
  check(r.err.find("internal error") == std::string::npos,
        "an internal error, not a bad-input message");
  check(!r.err.empty(), "no message on stderr");
  check(r.err.size() + r.out.size() < 16384u,
        "the message echoes the input back (" + std::to_string(r.err.size()) + " bytes)");
  const bool named = std::any_of(c.tokens.begin(), c.tokens.end(), [&](const std::string& t) {
    return r.err.find(t) != std::string::npos;
  });
  check(named, "the message names none of " + ::testing::PrintToString(c.tokens));
  check(Listing(dir) == dir_before,
        "partial output left: " + ::testing::PrintToString(Listing(dir)));
  check(Listing(inputs) == inputs_before, "the inputs folder changed");
  fs::remove_all(dir);
  if (problems.empty()) return;
  std::string text = cmd + "\n";
  for (const auto& p : problems) text += "  - " + p + "\n";
  text += r.Describe().substr(0, 1500);
  ADD_FAILURE() << text;
}

INSTANTIATE_TEST_SUITE_P(Matrix, BadInput, ::testing::ValuesIn(Cases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
