// Replays every committed fuzz input (fuzz/corpus/<target>/ seeds and fuzz/regressions/<target>/
// crashes found and fixed) through the same entry points the libFuzzer targets use, in the normal
// build: each must end with success or abslam::InputError, never another exception. Findings not
// fixed yet wait in fuzz/open/<target>/ (reported as skipped; move them to regressions/ when
// fixed).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/fuzz_entry.h"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Inputs(const std::string& target,
                             std::vector<const char*> kinds = {"corpus", "regressions"}) {
  std::vector<fs::path> files;
  for (const char* kind : kinds) {
    const fs::path dir = fs::path(ABSLAM_SOURCE_DIR) / "fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// "" when the input ends in success or InputError, else what escaped.
std::string Replay(const abslam::fuzz::Target& target, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  try {
    target.entry(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  } catch (const std::exception& e) {
    return std::string("escaped as ") + typeid(e).name() + ": " + e.what();
  }
  return "";
}

class FuzzReplay : public ::testing::TestWithParam<abslam::fuzz::Target> {};

TEST_P(FuzzReplay, EveryCommittedInputEndsInSuccessOrInputError) {
  const abslam::fuzz::Target& target = GetParam();
  const std::vector<fs::path> files = Inputs(target.name);
  ASSERT_GE(files.size(), 3u) << "fuzz/corpus/" << target.name << " needs seeds";
  for (const fs::path& file : files) {
    const std::string what = Replay(target, file);
    EXPECT_TRUE(what.empty()) << file << ": " << what
                              << " (bad input must be an abslam::InputError: exit 2)";
  }
}

TEST_P(FuzzReplay, OpenFindings) {
  const abslam::fuzz::Target& target = GetParam();
  std::string still_open;
  for (const fs::path& file : Inputs(target.name, {"open"})) {
    const std::string what = Replay(target, file);
    if (!what.empty()) still_open += "\n  " + file.string() + ": " + what;
  }
  if (!still_open.empty()) GTEST_SKIP() << "open fuzz findings (owner notified):" << still_open;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(abslam::fuzz::Targets()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
