// `abslam generate` end to end through the binary: the bad-input matrix (exit 2, a
// message naming the problem, nothing left behind), determinism of the manifest, SIGINT cleanup.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/common/abslam_shell.h"

namespace {
namespace fs = std::filesystem;

using abslam::testing_shell::Slurp;
using Result = abslam::testing_shell::ShellResult;

const std::string kAbslam = abslam::testing_shell::AbslamPath();

Result GenerateCmd(const std::string& args) {
  return abslam::testing_shell::RunAbslam("generate " + args);
}

class Generate : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("abslam-generate-test-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "out");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path Scenario(const std::string& name, const std::string& text) {
    const fs::path p = root_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // Nothing was written into the output parent (no sequence, no temporary folder).
  bool OutputEmpty() const { return fs::is_empty(root_ / "out"); }
  fs::path root_;
};

const char* kSmall =
    "name: small\nduration_s: 0.5\ncamera: {width: 160, height: 120, exposure_ms: 0}\n"
    "road: {route: [[0, 0], [60, 0]], bumps: [{at_m: 3, height_m: 0.1, length_m: 0.5}]}\n"
    "shake: {mount_vibration: {amplitude_deg: 0.2, freq_hz: 12}}\n";

TEST_F(Generate, MissingScenarioFile) {
  const Result r =
      GenerateCmd((root_ / "nope.yaml").string() + " -o " + (root_ / "out/seq").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("nope.yaml"), std::string::npos) << r.output;
  EXPECT_TRUE(OutputEmpty());
}

TEST_F(Generate, YamlSyntaxErrorNamesTheLine) {
  const fs::path s =
      Scenario("bad.yaml", "name: bad\nroad:\n  route: [[0, 0], [50, 0]\n  width_m: 7\n");
  const Result r = GenerateCmd(s.string() + " -o " + (root_ / "out/seq").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4:"), std::string::npos) << r.output;
  EXPECT_TRUE(OutputEmpty());
}

TEST_F(Generate, RouteWithOnePoint) {
  const fs::path s = Scenario("r.yaml", "name: r\nroad: {route: [[0, 0]], bumps: []}\n");
  const Result r = GenerateCmd(s.string() + " -o " + (root_ / "out/seq").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("road.route"), std::string::npos) << r.output;
  EXPECT_TRUE(OutputEmpty());
}

TEST_F(Generate, BumpPastTheEndOfTheRoute) {
  const fs::path s = Scenario(
      "b.yaml", "name: b\nroad: {route: [[0, 0], [50, 0]], bumps: [{at_m: 10}, {at_m: 70}]}\n");
  const Result r = GenerateCmd(s.string() + " -o " + (root_ / "out/seq").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("road.bumps[1].at_m"), std::string::npos) << r.output;
  EXPECT_TRUE(OutputEmpty());
}

TEST_F(Generate, UnwritableOutputFolder) {
  const fs::path s = Scenario("s.yaml", kSmall);
  const Result r =
      GenerateCmd(s.string() + " -o /proc/abslam-cannot-write/seq --placeholder-images --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/proc/abslam-cannot-write"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/proc/abslam-cannot-write"));
}

TEST_F(Generate, ExistingOutputFolder) {
  const fs::path s = Scenario("s.yaml", kSmall);
  fs::create_directories(root_ / "out/seq");
  std::ofstream(root_ / "out/seq/mine.txt") << "keep";
  const Result r = GenerateCmd(s.string() + " -o " + (root_ / "out/seq").string() +
                               " --placeholder-images --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("already exists"), std::string::npos) << r.output;
  EXPECT_EQ(Slurp(root_ / "out/seq/mine.txt"), "keep");
  EXPECT_EQ(std::distance(fs::directory_iterator(root_ / "out"), fs::directory_iterator()), 1);
  // --force replaces it.
  const Result f = GenerateCmd(s.string() + " -o " + (root_ / "out/seq").string() +
                               " --placeholder-images --quiet --force");
  EXPECT_EQ(f.code, 0) << f.output;
  EXPECT_TRUE(fs::exists(root_ / "out/seq/manifest.json"));
  EXPECT_FALSE(fs::exists(root_ / "out/seq/mine.txt"));
}

TEST_F(Generate, OverridesAndSummaryLine) {
  const fs::path s = Scenario("s.yaml", kSmall);
  const Result r = GenerateCmd(s.string() + " -o " + (root_ / "out/seq").string() +
                               " --placeholder-images --quiet --duration 1 --seed 9 --shake 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("generate: 31 frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" fps"), std::string::npos);
  const std::string resolved = Slurp(root_ / "out/seq/scenario.yaml");
  EXPECT_NE(resolved.find("seed: 9"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("duration_s: 1"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("scale: 2"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("rolling_shutter_ms: 0"), std::string::npos) << resolved;
}

TEST_F(Generate, ManifestIsDeterministic) {
  const fs::path s = Scenario("s.yaml", kSmall);
  ASSERT_EQ(GenerateCmd(s.string() + " -o " + (root_ / "out/a").string() +
                        " --placeholder-images --quiet")
                .code,
            0);
  ASSERT_EQ(GenerateCmd(s.string() + " -o " + (root_ / "out/b").string() +
                        " --placeholder-images --quiet")
                .code,
            0);
  const std::string a = Slurp(root_ / "out/a/manifest.json"),
                    b = Slurp(root_ / "out/b/manifest.json");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  // A different seed changes the mount vibration and so the ground truth.
  ASSERT_EQ(GenerateCmd(s.string() + " -o " + (root_ / "out/c").string() +
                        " --placeholder-images --quiet --seed 1")
                .code,
            0);
  EXPECT_NE(Slurp(root_ / "out/a/groundtruth.txt"), Slurp(root_ / "out/c/groundtruth.txt"));
}

TEST_F(Generate, InterruptLeavesNothingBehind) {
  const fs::path s = Scenario("long.yaml",
                              "name: long\nduration_s: 600\ncamera: {width: 160, height: 120}\n"
                              "road: {route: [[0, 0], [7000, 0]], bumps: []}\n");
  const std::string out = (root_ / "out/seq").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(kAbslam.c_str(), "abslam", "generate", s.c_str(), "-o", out.c_str(),
          "--placeholder-images", "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the temporary folder exists, then interrupt.
  for (int i = 0; i < 200 && OutputEmpty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  EXPECT_TRUE(OutputEmpty());
}

}  // namespace
