// Interrupted runs: `generate` killed mid-way by SIGINT or SIGTERM leaves no folder that
// looks complete (nothing at the output path, no staging folder left); after SIGKILL at least the
// output path stays absent. A `suite` killed mid-way resumes with --resume and loses no result
// that had finished: the finished job is reused (not run again) and the report lists every job.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/tools/badinput/cli_run.h"

namespace {

namespace fs = std::filesystem;
using namespace abslam::testing_cli;
using Clock = std::chrono::steady_clock;

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// Long enough that a kill after ~1 s lands mid-way: 8000 placeholder frames at 320x240 (800 m at
// 1 m/s; ~1000 frames/s, physics-bound). It must be a valid scenario (duration_s <= 3600): an
// invalid one exits 2 at once, and every check below would pass without a kill mid-way.
const char* kLongScenario = R"(name: interrupt-long
duration_s: 3600
vehicle: {speed_mps: 1}
camera: {width: 320, height: 240, fps: 10, exposure_ms: 0}
road: {route: [[0, 0], [800, 0]], bumps: []}
)";

// Waits until `dir` holds an entry (the staging folder) or `max_s` passes; true if it did.
bool WaitForEntry(const fs::path& dir, double max_s) {
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < max_s) {
    std::error_code ec;
    if (fs::directory_iterator(dir, ec) != fs::directory_iterator()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

class GenerateKilled : public ::testing::TestWithParam<int> {};

TEST_P(GenerateKilled, LeavesNoFolderThatLooksComplete) {
  const int sig = GetParam();
  const fs::path dir = FreshDir("gen-killed-" + std::to_string(sig));
  Write(dir / "s.yaml", kLongScenario);
  const fs::path out_parent = dir / "out";
  fs::create_directories(out_parent);
  const pid_t pid = SpawnAbslam({"generate", (dir / "s.yaml").string(), "-o",
                                 (out_parent / "seq").string(), "--quiet", "--placeholder-images"},
                                dir, dir / "stdout.txt", dir / "stderr.txt");
  ASSERT_TRUE(WaitForEntry(out_parent, 20.0)) << "generate made no staging folder";
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // some frames written
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "generate ended before the signal";
  ASSERT_EQ(::kill(pid, sig), 0);
  const CliResult r = WaitAbslam(pid, 60.0, dir / "stdout.txt", dir / "stderr.txt");
  ASSERT_FALSE(r.timed_out) << "generate did not stop on signal " << sig;
  EXPECT_FALSE(fs::exists(out_parent / "seq" / "manifest.json"))
      << "a complete-looking folder after signal";
  EXPECT_FALSE(fs::exists(out_parent / "seq")) << "the output path exists after signal " << sig;
  if (sig != SIGKILL) {
    EXPECT_TRUE(Listing(out_parent).empty()) << "staging folder left after signal " << sig << ": "
                                             << ::testing::PrintToString(Listing(out_parent));
    EXPECT_EQ(r.code, 128 + sig) << "an interrupted generate reports the signal";
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, GenerateKilled, ::testing::Values(SIGINT, SIGTERM, SIGKILL),
                         [](const auto& info) {
                           return std::string(info.param == SIGINT    ? "SIGINT"
                                              : info.param == SIGTERM ? "SIGTERM"
                                                                      : "SIGKILL");
                         });

// Two short scenarios x one mode, one job at a time: kill the suite once the first job has
// finished, then resume.
TEST(SuiteKilled, ResumeKeepsFinishedResults) {
  const fs::path dir = FreshDir("suite-killed");
  for (const char* name : {"resume-a", "resume-b"}) {
    Write(dir / "scenarios" / (std::string(name) + ".yaml"),
          std::string("name: ") + name +
              "\nduration_s: 3\ncamera: {width: 320, height: 240, fps: 10, exposure_ms: 0}\n"
              "road: {route: [[0, 0], [60, 0]], bumps: []}\n");
  }
  const std::vector<std::string> args = {"suite",    (dir / "scenarios").string(),
                                         "--modes",  "ab",
                                         "-j",       "1",
                                         "--report", (dir / "report").string(),
                                         "--cache",  (dir / "cache").string()};
  const pid_t pid = SpawnAbslam(args, dir, dir / "stdout1.txt", dir / "stderr1.txt");
  // Wait for the first finished job record.
  fs::path first;
  const auto t0 = Clock::now();
  while (first.empty() && std::chrono::duration<double>(Clock::now() - t0).count() < 600) {
    std::error_code ec;
    if (fs::is_directory(dir / "report" / "jobs", ec)) {
      for (const auto& e : fs::recursive_directory_iterator(dir / "report" / "jobs", ec)) {
        if (e.path().filename() == "result.json") first = e.path();
      }
    }
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "suite ended before it could be killed";
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_FALSE(first.empty()) << "no job finished within 600 s";
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const CliResult killed = WaitAbslam(pid, 120.0, dir / "stdout1.txt", dir / "stderr1.txt");
  ::kill(-pid, SIGKILL);  // any job process left in the suite's group
  ASSERT_FALSE(killed.timed_out) << "suite did not stop on SIGTERM";
  ASSERT_TRUE(fs::exists(first)) << "the finished job's result was lost by the kill";
  const nlohmann::json before = nlohmann::json::parse(ReadAll(first));
  const auto mtime = fs::last_write_time(first);

  std::vector<std::string> resume = args;
  resume.push_back("--resume");
  const CliResult r = RunAbslam(resume, dir, 900.0);
  ASSERT_TRUE(r.exited) << r.Describe();
  EXPECT_TRUE(r.code == 0 || r.code == 1)
      << r.Describe();  // 1: a run below completion, still reported
  const nlohmann::json results = nlohmann::json::parse(ReadAll(dir / "report" / "results.json"));
  ASSERT_EQ(results["results"].size(), 2u) << results.dump(1);
  // The finished job was kept, not recomputed.
  EXPECT_EQ(fs::last_write_time(first), mtime);
  bool found = false;
  for (const auto& rec : results["results"]) {
    if (rec.value("job_id", "") == before.value("job_id", "")) {
      found = true;
      EXPECT_EQ(rec.value("wall_s", -1.0), before.value("wall_s", -2.0))
          << "the finished job ran again";
    }
  }
  EXPECT_TRUE(found) << "the finished job is missing from the resumed report";
  fs::remove_all(dir);
}

}  // namespace
