// tools/suite against a stand-in abslam (fake_abslam.sh): process limits, parsing of modes,
// shards and baselines, the cache, resume, regressions, shards + merge, stress summary and the
// report files. Does not depend on the real generate/run/eval.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tests/common/real_data.h"
#include "tests/tools/badinput/cli_run.h"
#include "tests/tools/suite/test_support.h"
#include "tools/suite/process.h"
#include "tools/suite/report.h"
#include "tools/suite/results.h"
#include "tools/suite/stress.h"
#include "tools/suite/suite.h"

namespace abslam::suite {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const std::string kFake = std::string(ABSLAM_SOURCE_DIR) + "/tests/tools/suite/fake_abslam.sh";

class SuiteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("abslam-suite-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "scen");
    calls_ = root_ / "calls.txt";
    ::setenv("FAKE_CALLS", calls_.c_str(), 1);
  }
  void TearDown() override { fs::remove_all(root_); }

  void Scenario(const std::string& name, const std::string& marker = "") {
    std::ofstream(root_ / "scen" / (name + ".yaml"))
        << "name: " << name << "\n# fake: " << marker << "\n";
  }
  SuiteOptions Options(const std::string& report = "rep") {
    SuiteOptions o;
    o.inputs = {(root_ / "scen").string()};
    o.runner.abslam_exe = kFake;
    o.runner.report_dir = root_ / report;
    o.runner.cache_dir = root_ / "cache";
    o.runner.parallel = 2;
    o.runner.job_timeout_s = 3;
    if (fs::exists(root_ / "baseline.json")) o.baseline = (root_ / "baseline.json").string();
    o.duration_s = 10;
    return o;
  }
  int Calls(const std::string& what) {
    std::ifstream in(calls_);
    int n = 0;
    for (std::string line; std::getline(in, line);) n += line.rfind(what, 0) == 0;
    return n;
  }
  // Stress options on the fake binary, reporting to root_/stress, 2 jobs at once.
  StressOptions FakeStress(const std::string& input, const std::string& amplitudes, int seeds = 1) {
    StressOptions o;
    o.input = input;
    o.amplitudes = amplitudes;
    o.seeds = seeds;
    o.runner.abslam_exe = kFake;
    o.runner.report_dir = root_ / "stress";
    o.runner.cache_dir = root_ / "cache";
    o.runner.parallel = 2;
    return o;
  }
  json Results(const std::string& report = "rep") {
    return json::parse(ReadFileToString(root_ / report / "results.json"));
  }
  json Find(const json& results, const std::string& id) {
    for (const auto& r : results["results"]) {
      if (r["job_id"] == id) return r;
    }
    return nullptr;
  }
  fs::path root_, calls_;
};

TEST(Process, TimeLimitKillsTheWholeGroupAndCrashesAreReported) {
  const fs::path log =
      fs::temp_directory_path() / ("abslam-proc-" + std::to_string(::getpid()) + ".log");
  fs::remove(log);
  const ProcessResult hang =
      RunProcess({"/bin/sh", "-c", "sleep 30 & echo started; sleep 30"}, log, 0.5);
  EXPECT_TRUE(hang.timed_out);
  EXPECT_FALSE(hang.Ok());
  EXPECT_LT(hang.wall_s, 5.0);
  const ProcessResult crash = RunProcess({"/bin/sh", "-c", "kill -SEGV $$"}, log, 5);
  EXPECT_EQ(crash.term_signal, 11);
  const ProcessResult code = RunProcess({"/bin/sh", "-c", "echo to-log; exit 3"}, log, 5);
  EXPECT_TRUE(code.exited);
  EXPECT_EQ(code.exit_code, 3);
  const std::string text = ReadFileToString(log);
  EXPECT_NE(text.find("started"), std::string::npos);
  EXPECT_NE(text.find("to-log"), std::string::npos);
  EXPECT_NE(text.find("timed out"), std::string::npos);
  EXPECT_EQ(CaptureOutput({"/bin/echo", "hello"}), "hello");
  fs::remove(log);
}

TEST_F(SuiteTest, KilledSuiteTakesItsRunningJobsWithIt) {
  Scenario("hangs", "hang");
  const pid_t suite_pid = ::fork();
  if (suite_pid == 0) {
    SuiteOptions o = Options();
    o.runner.job_timeout_s = 100;
    o.modes = "ab";
    RunSuite(o);
    ::_exit(0);
  }
  const fs::path pgid_file = root_ / "rep/jobs/hangs__ab/traj.txt.pgid";
  for (int i = 0; i < 200 && !(fs::exists(pgid_file) && fs::file_size(pgid_file) > 0); ++i)
    ::usleep(50000);
  ASSERT_TRUE(fs::exists(pgid_file));
  const pid_t job_group = std::stoi(ReadFileToString(pgid_file));
  EXPECT_EQ(::kill(-job_group, 0), 0);  // the job runs
  ::kill(suite_pid, SIGTERM);
  int status = 0;
  ::waitpid(suite_pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
  // Gone with the suite: no live (non-zombie) process left in the job's group.
  auto live_in_group = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator("/proc")) {
      std::ifstream stat(e.path() / "stat");
      std::string line;
      if (!std::getline(stat, line) || line.rfind(')') == std::string::npos) continue;
      std::istringstream rest(line.substr(line.rfind(')') + 2));
      char state = 0;
      int ppid = 0, pgrp = 0;
      rest >> state >> ppid >> pgrp;
      n += pgrp == job_group && state != 'Z';
    }
    return n;
  };
  for (int i = 0; i < 40 && live_in_group() > 0; ++i) ::usleep(50000);
  EXPECT_EQ(live_in_group(), 0);
  ::kill(-job_group, SIGKILL);
}

TEST(Parsing, ModesShardsAmplitudes) {
  EXPECT_EQ(SystemNames(ResolveSystems("orb,ab,orb", "nowhere")),
            (std::vector<std::string>{"orb", "ab"}));
  EXPECT_THROW(ResolveSystems("orb,fast", "nowhere"), InputError);
  try {
    ResolveSystems("orb,fast", "nowhere");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown system 'fast'"), std::string::npos);
  }
  EXPECT_THROW(ParseShard("3/2"), InputError);
  EXPECT_THROW(ParseShard("0/2"), InputError);
  EXPECT_THROW(ParseShard("1-2"), InputError);
  // Shards 1..N partition any job count.
  for (int n = 1; n <= 5; ++n) {
    for (int count : {1, 2, 7, 12}) {
      int total = 0;
      for (int i = 0; i < count; ++i) {
        int owners = 0;
        for (int k = 1; k <= n; ++k)
          owners += ParseShard(std::to_string(k) + "/" + std::to_string(n)).Contains(i, count);
        EXPECT_EQ(owners, 1);
        total += owners;
      }
      EXPECT_EQ(total, count);
    }
  }
  EXPECT_EQ(ParseAmplitudes("2,0,1,1"), (std::vector<double>{0, 1, 2}));
  EXPECT_THROW(ParseAmplitudes("1,-1"), InputError);
}

TEST(StatsCsv, ExtractionRatiosComeFromTheTimingSidecar) {
  const fs::path dir = testing_support::TempRoot("abslam-stats-csv");
  fs::create_directories(dir);
  std::string stats = "timestamp,state,track_ms\n";
  for (int i = 0; i < 5; ++i) stats += std::to_string(i) + "," + (i < 4 ? "ok" : "lost") + ",\n";
  WriteFileAtomic(dir / "stats.csv", stats);
  // Four extracted frames and a skipped one (no extraction), which the ratios leave out.
  WriteFileAtomic(dir / "stats.timing.csv",
                  "timestamp,track_ms,track_cpu_ms,extract_ms,extract_cpu_ms\n"
                  "0,10,9,4,3\n1,8,7,4,3\n2,6,5,3,2\n3,12,11,5,4\n4,0,0,0,0\n");
  std::optional<TrackStats> t = ReadStatsCsv(dir / "stats.csv");
  ASSERT_TRUE(t && t->x_extract);
  EXPECT_EQ(t->frames, 5);
  EXPECT_EQ(t->tracked, 4);
  // track_ms 6, 8, 10, 12: median 9, p95 11.7; extraction median 4. CPU: 8 and 10.7 over 3.
  EXPECT_NEAR(t->x_extract->median, 9.0 / 4, 1e-12);
  EXPECT_NEAR(t->x_extract->p95, 11.7 / 4, 1e-12);
  EXPECT_NEAR(t->x_extract->cpu_median, 8.0 / 3, 1e-12);
  EXPECT_NEAR(t->x_extract->cpu_p95, 10.7 / 3, 1e-12);
  // A sidecar without the extraction columns still gives the timings, and no ratios.
  WriteFileAtomic(dir / "stats.timing.csv",
                  "timestamp,track_ms,track_cpu_ms\n0,10,9\n1,8,7\n2,6,5\n3,12,11\n4,0,0\n");
  t = ReadStatsCsv(dir / "stats.csv");
  ASSERT_TRUE(t);
  EXPECT_FALSE(t->x_extract);
  EXPECT_NEAR(t->track_ms_median, 8.0, 1e-12);
  fs::remove_all(dir);
}

TEST(CacheKey, ChangesWithContentOverridesOnly) {
  Job a;
  a.input.name = "s";
  a.input.content = "name: s\n";
  a.mode = "orb";
  Job b = a;
  b.mode = "ab";
  EXPECT_EQ(a.CacheKey(), b.CacheKey());  // the modes share one sequence
  b.input.content = "name: s\nseed: 1\n";
  EXPECT_NE(a.CacheKey(), b.CacheKey());
  b = a;
  b.duration_s = 3;
  EXPECT_NE(a.CacheKey(), b.CacheKey());
  b = a;
  b.amplitude = 2;
  EXPECT_NE(a.CacheKey(), b.CacheKey());
  EXPECT_NE(a.CacheKey().find(AbslamVersion().empty() ? "" : "s-"), std::string::npos);
}

TEST_F(SuiteTest, ASequenceReachedThroughALinkSharesItsCacheEntry) {
  const fs::path seq = root_ / "real" / "clip";
  fs::create_directories(seq);
  std::ofstream(seq / "rgb.txt") << "0 rgb/0.png\n";
  std::ofstream(seq / "groundtruth.txt") << "0 0 0 0 0 0 0 1\n";
  fs::create_directory_symlink(root_ / "real", root_ / "linked");
  const fs::path other = root_ / "copy" / "clip";
  fs::create_directories(other);
  fs::copy(seq, other, fs::copy_options::recursive);

  Job direct;
  direct.input = LoadSequenceInput(seq);
  Job linked = direct;
  linked.input = LoadSequenceInput(root_ / "linked" / "clip");
  Job copied = direct;
  copied.input = LoadSequenceInput(other);
  EXPECT_EQ(direct.CacheKey(), linked.CacheKey());
  EXPECT_NE(direct.CacheKey(), copied.CacheKey());  // a different folder may hold other pixels
}

TEST_F(SuiteTest, CrashHangAndLossAreFailedWithLogsAndTheOthersGoOn) {
  Scenario("good", "ate=0.4");
  Scenario("crashy", "crash");
  Scenario("hangs", "hang");
  Scenario("lossy", "lose");
  EXPECT_EQ(RunSuite(Options()), 1);  // crashed/timed-out jobs make exit 1
  const json res = Results();
  ASSERT_EQ(res["results"].size(), 8u);
  EXPECT_EQ(Find(res, "good__orb")["status"], "pass");
  EXPECT_EQ(Find(res, "good__ab")["status"], "pass");
  EXPECT_EQ(Find(res, "crashy__orb")["status"], "pass");
  EXPECT_EQ(Find(res, "crashy__ab")["status"], "failed");
  EXPECT_NE(Find(res, "crashy__ab")["error"].get<std::string>().find("signal 11"),
            std::string::npos);
  EXPECT_NE(Find(res, "hangs__orb")["error"].get<std::string>().find("timed out"),
            std::string::npos);
  EXPECT_EQ(Find(res, "lossy__ab")["status"], "failed");  // completion 0.5 < 0.9
  EXPECT_NEAR(Find(res, "lossy__ab")["completion"].get<double>(), 0.5, 1e-9);
  // The record fields (docs/systems.md), STATS.csv figures (track_ms 10..19 over 10 frames).
  const json good = Find(res, "good__ab");
  for (const char* k :
       {"scenario", "mode", "n_gt", "completion", "ate", "ate_pct", "rpe_trans", "rpe_rot_deg",
        "frames", "track_ms_median", "track_ms_p95", "fps", "wall_s", "status"}) {
    EXPECT_TRUE(good.contains(k)) << k;
  }
  EXPECT_EQ(good["frames"], 10);
  EXPECT_NEAR(good["track_ms_median"].get<double>(), 14.5, 1e-9);
  EXPECT_NEAR(good["track_ms_p95"].get<double>(), 18.55, 1e-9);
  EXPECT_TRUE(
      fs::is_regular_file(root_ / "rep" / Find(res, "hangs__ab")["log"].get<std::string>()));
  EXPECT_TRUE(fs::is_regular_file(root_ / "rep/jobs/good__ab/result.json"));
  // One generate per scenario, shared by both modes.
  EXPECT_EQ(Calls("generate"), 4);
  const std::string md = ReadFileToString(root_ / "rep/report.md");
  EXPECT_NE(md.find("| `crashy` | 1.000 | 0.020 | x | x |"), std::string::npos) << md;
  const std::string html = ReadFileToString(root_ / "rep/index.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);  // nothing fetched from a network
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

TEST_F(SuiteTest, CacheSkipsGenerateAndResumeSkipsCompleteJobs) {
  Scenario("one", "ate=0.4");
  Scenario("two", "ate=0.2");
  EXPECT_EQ(RunSuite(Options()), 0);
  EXPECT_EQ(Calls("generate"), 2);
  EXPECT_EQ(Calls("run"), 4);
  EXPECT_EQ(RunSuite(Options()), 0);  // cached sequences: SLAM only
  EXPECT_EQ(Calls("generate"), 2);
  EXPECT_EQ(Calls("run"), 8);
  // A killed suite: one job's result lost; --resume re-runs only that one.
  fs::remove(root_ / "rep/jobs/two__ab/result.json");
  SuiteOptions o = Options();
  o.runner.resume = true;
  EXPECT_EQ(RunSuite(o), 0);
  EXPECT_EQ(Calls("run"), 9);
  EXPECT_EQ(Results()["results"].size(), 4u);
  // Editing a scenario changes its key: regenerated on the next run.
  std::ofstream(root_ / "scen/one.yaml", std::ios::app) << "seed: 3\n";
  EXPECT_EQ(RunSuite(o), 0);
  EXPECT_EQ(Calls("generate"), 3);
}

TEST_F(SuiteTest, BaselineRegressionExitsOneAndUpdateRewritesIt) {
  Scenario("one", "ate=0.4");
  SuiteOptions o = Options();
  o.update_baseline = true;
  o.baseline = (root_ / "baseline.json").string();
  EXPECT_EQ(RunSuite(o), 0);
  const Baseline b = LoadBaseline(root_ / "baseline.json");
  ASSERT_EQ(b.entries.size(), 2u);
  EXPECT_EQ(b.Find("one", "ab"), nullptr);  // entries are per duration: these runs were cut to 10 s
  ASSERT_NE(b.Find("one", "ab", 10.0), nullptr);
  EXPECT_NEAR(b.Find("one", "ab", 10.0)->ate_pct, 0.8, 1e-9);
  EXPECT_EQ(RunSuite(Options()), 0);  // same figures: pass
  // The scenario gets worse: ATE doubles beyond the tolerance.
  std::ofstream(root_ / "scen/one.yaml") << "name: one\n# fake: ate=0.8\n";
  EXPECT_EQ(RunSuite(Options()), 1);
  const json res = Results();
  EXPECT_EQ(Find(res, "one__ab")["status"], "regression");
  EXPECT_EQ(res["regressions"].size(), 2u);
  EXPECT_NE(ReadFileToString(root_ / "rep/report.md").find("⚠ **one__ab**"), std::string::npos);
  EXPECT_NE(ReadFileToString(root_ / "rep/index.html").find("class=reg"), std::string::npos);
}

TEST_F(SuiteTest, ReportsNameTheBinarysCommitAndATreeThatHasMovedOn) {
  // The build records a full hash (with "-dirty" for changed tracked files), or "unknown".
  EXPECT_TRUE(std::regex_match(BuildCommit(), std::regex("[0-9a-f]{40}(-dirty)?|unknown")))
      << BuildCommit();
  Scenario("one", "ate=0.4");
  ASSERT_EQ(RunSuite(Options()), 0);
  EXPECT_EQ(Results()["commit"], BuildCommit());

  ReportInfo info;
  SetCommits(&info, "aaa", "aaa");
  EXPECT_EQ(info.commit, "aaa");
  EXPECT_EQ(info.tree_commit, "");
  SetCommits(&info, "aaa", "unknown");  // no work tree at hand: nothing to compare
  EXPECT_EQ(info.tree_commit, "");
  info.machine = MachineInfo();
  SetCommits(&info, "aaa", "bbb-dirty");
  EXPECT_EQ(info.commit, "aaa");
  EXPECT_EQ(info.tree_commit, "bbb-dirty");
  WriteReport(root_ / "moved", {}, info);
  const json moved = Results("moved");
  EXPECT_EQ(moved["commit"], "aaa");
  EXPECT_EQ(moved["tree_commit"], "bbb-dirty");
  EXPECT_NE(ReadFileToString(root_ / "moved/report.md")
                .find("- commit: `aaa` (the binary's; the source tree is at `bbb-dirty`)"),
            std::string::npos);
  EXPECT_NE(ReadFileToString(root_ / "moved/index.html").find("<code>bbb-dirty</code>"),
            std::string::npos);
}

TEST_F(SuiteTest, BadInputThrowsNamingTheItem) {
  Scenario("one");
  std::ofstream(root_ / "scen/broken.yaml") << "name: Not_Valid\n";
  try {
    RunSuite(Options());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.yaml"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Calls("generate"), 0);  // nothing ran
  std::ofstream(root_ / "typo.yaml") << "name: typo\nvehicle: {preset: car, sped_mps: 3}\n";
  SuiteOptions typo = Options();
  typo.inputs = {(root_ / "typo.yaml").string()};
  try {
    RunSuite(typo);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.sped_mps"), std::string::npos) << e.what();
  }
  SuiteOptions o = Options();
  o.keep_going = true;
  EXPECT_EQ(RunSuite(o), 2);
  EXPECT_EQ(Results()["results"].size(), 2u);
  fs::remove(root_ / "scen/broken.yaml");
  std::ofstream(root_ / "baseline.json")
      << "{\"abslam_baseline\": 1, \"runs\": [{\"scenario\": \"one\"}]";
  EXPECT_THROW(RunSuite(Options()), InputError);
  std::ofstream(root_ / "baseline.json")
      << R"({"abslam_baseline": 1, "runs": [{"scenario": "one", "mode": "ab",
      "completion": 1, "ate_pct": "high", "rpe": 0.1}]})";
  try {
    RunSuite(Options());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("runs[0].ate_pct"), std::string::npos) << e.what();
  }
  o = Options();
  o.shard = "3/2";
  EXPECT_THROW(RunSuite(o), InputError);
  o = Options();
  o.modes = "orb,xyz";
  EXPECT_THROW(RunSuite(o), InputError);
}

TEST_F(SuiteTest, ShardsMergeIntoTheFullReport) {
  for (const char* s : {"a", "b", "c"}) Scenario(s, "ate=0.3");
  for (const char* shard : {"1/2", "2/2"}) {
    SuiteOptions o = Options(std::string("shard") + shard[0]);
    o.shard = shard;
    EXPECT_EQ(RunSuite(o), 0);
  }
  const size_t n1 = Results("shard1")["results"].size(), n2 = Results("shard2")["results"].size();
  EXPECT_EQ(n1 + n2, 6u);
  EXPECT_EQ(n1, 3u);
  MergeOptions m;
  m.shard_dirs = {root_ / "shard2", root_ / "shard1"};
  m.report_dir = root_ / "merged";
  EXPECT_EQ(MergeReports(m), 0);
  const json merged = Results("merged");
  ASSERT_EQ(merged["results"].size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(merged["results"][i]["job_index"], i);
  EXPECT_TRUE(fs::is_regular_file(root_ / "merged/jobs/c__ab/traj.png"));
  m.shard_dirs = {root_ / "nothing-here"};
  EXPECT_THROW(MergeReports(m), InputError);
}

TEST_F(SuiteTest, StressFindsTheBreakdownAmplitudePerMode) {
  Scenario("bumpy", "ate=0.4");
  const StressOptions o = FakeStress((root_ / "scen/bumpy.yaml").string(), "0,1,2,4,8");
  EXPECT_EQ(RunStress(o), 0);
  const json res = Results("stress");
  std::printf("%s\n", res["stress"].dump().c_str());
  // The fake loses track at amplitude >= 2 (orb) and >= 8 (ab); ATE % = 0.4 (1 + a) crosses 3 % at
  // a = 6.5.
  EXPECT_EQ(res["stress"]["breakdown"]["orb"], 2.0);
  EXPECT_EQ(res["stress"]["breakdown"]["ab"], 8.0);
  EXPECT_NEAR(res["stress"]["ab_over_orb"].get<double>(), 4.0, 1e-12);
  EXPECT_EQ(res["results"].size(), 10u);
  EXPECT_TRUE(res["results"][0].contains("amplitude"));
  EXPECT_NE(ReadFileToString(root_ / "stress/index.html").find("<svg"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(root_ / "stress/stress.svg"));
  EXPECT_EQ(Calls("generate"), 5);  // one sequence per amplitude
}

TEST_F(SuiteTest, StressJudgesRunsByTheGivenSuccessCriterion) {
  Scenario("bumpy", "ate=0.4");
  StressOptions o = FakeStress((root_ / "scen/bumpy.yaml").string(), "0,1,2,4,8");
  o.success.min_completion = 0.95;
  o.success.max_ate_pct = 1.0;
  EXPECT_EQ(RunStress(o), 0);
  const json res = Results("stress");
  // ATE % = 0.4 (1 + a): 0.8 % at a = 1 holds, 1.2 % at a = 2 does not, so ab now breaks at 2
  // (at 8 under the default 3 %); orb still loses track at 2.
  EXPECT_EQ(res["stress"]["breakdown"]["ab"], 2.0);
  EXPECT_EQ(res["stress"]["breakdown"]["orb"], 2.0);
  EXPECT_EQ(res["stress"]["success"]["min_completion"], 0.95);
  EXPECT_EQ(res["stress"]["success"]["max_ate_pct"], 1.0);
  EXPECT_EQ(res["stress"]["rows"][1]["modes"]["ab"]["runs_ok"], 1);
  EXPECT_EQ(res["stress"]["rows"][2]["modes"]["ab"]["runs_ok"], 0);
  EXPECT_EQ(res["stress"]["rows"][2]["modes"]["ab"]["broken"], true);
  const std::string md = ReadFileToString(root_ / "stress/report.md");
  EXPECT_NE(md.find("A run is ok at completion >= 0.95 and ATE <= 1 % of the path"),
            std::string::npos)
      << md;
  EXPECT_NE(ReadFileToString(root_ / "stress/stress.svg").find(">1 %<"), std::string::npos);
  EXPECT_NE(ReadFileToString(root_ / "stress/index.html")
                .find("completion &ge; 0.95 and ATE &le; 1 % of the path"),
            std::string::npos);

  // A looser bound counts the runs that lose track (the fake keeps a third of the frames): orb at
  // amplitude 2 now holds, and it breaks where its ATE passes 3 %, as ab does.
  o.success = SuccessCriterion{};
  o.success.min_completion = 0.3;
  EXPECT_EQ(RunStress(o), 0);
  const json loose = Results("stress");
  EXPECT_EQ(loose["stress"]["rows"][2]["modes"]["orb"]["runs_ok"], 1);
  EXPECT_EQ(loose["stress"]["breakdown"]["orb"], 8.0);

  o.success.max_ate_pct = 0;
  EXPECT_THROW(RunStress(o), InputError);
  o.success = SuccessCriterion{};
  o.success.min_completion = 1.5;
  EXPECT_THROW(RunStress(o), InputError);
}

TEST_F(SuiteTest, StressOnAScenarioWithSeedsGeneratesEachSeed) {
  Scenario("bumpy", "ate=0.4");
  const StressOptions o = FakeStress((root_ / "scen/bumpy.yaml").string(), "0,2", 3);
  EXPECT_EQ(RunStress(o), 0);
  const json res = Results("stress");
  EXPECT_EQ(res["results"].size(), 12u);  // 2 amplitudes x 3 seeds x 2 modes
  EXPECT_EQ(Calls("generate"), 6);        // one sequence per amplitude and seed
  for (int seed = 0; seed < 3; ++seed) {
    std::ifstream in(calls_);
    int with_seed = 0;
    for (std::string line; std::getline(in, line);) {
      with_seed += line.rfind("generate", 0) == 0 &&
                   line.find("--seed " + std::to_string(seed)) != std::string::npos;
    }
    EXPECT_EQ(with_seed, 2) << "seed " << seed << ": one generate per amplitude";
  }
  EXPECT_EQ(res["stress"]["rows"][1]["modes"]["orb"]["runs"], 3);
  EXPECT_EQ(res["stress"]["breakdown"]["orb"], 2.0);
}

TEST_F(SuiteTest, StressOnARecordedSequenceShakesEachAmplitudeAndSeed) {
  ABSLAM_SKIP_WITHOUT_KITTI_CLIP();
  const fs::path seq = root_ / "kitti-like";
  testing_cli::CopyKittiSlice(seq, 0, 20);  // real KITTI layout, 1226 px wide
  const StressOptions o = FakeStress(seq.string(), "0,2", 2);
  EXPECT_EQ(RunStress(o), 0);
  const json res = Results("stress");
  EXPECT_EQ(res["results"].size(), 8u);
  EXPECT_EQ(Calls("shake"), 4);  // one shaken copy per amplitude and seed, shared by the modes
  EXPECT_EQ(Calls("generate"), 0);
  EXPECT_EQ(res["stress"]["breakdown"]["orb"], 2.0);
  EXPECT_TRUE(res["stress"]["breakdown"]["ab"].is_null());
  EXPECT_EQ(res["stress"]["rows"][1]["modes"]["orb"]["runs"], 2);
  EXPECT_EQ(res["stress"]["rows"][1]["modes"]["orb"]["runs_ok"], 0);
  EXPECT_NE(res["stress"]["unit"].get<std::string>().find("degrees"), std::string::npos);
  EXPECT_TRUE(Find(res, "kitti-like__a2__s1__ab").is_object());
  // Every run on a shaken copy (cropped below 1200 px) keeps the original's 2000 features.
  const fs::path settings = root_ / "stress" / "jobs" / "kitti-like__a2__s1__ab" / "settings.yaml";
  EXPECT_NE(ReadFileToString(settings).find("ORBextractor.nFeatures: 2000\n"), std::string::npos)
      << settings;
}

}  // namespace
}  // namespace abslam::suite
