// Variants of the built-in modes (docs/systems.md, "Variants of orb and ab"): a system file with
// `builtin:` and a settings overlay, inline or from a file; its strict keys; the settings file of
// one run (a shaken copy's nFeatures, which the overlay overrides); the check of the overlay
// before any job; and a suite through the stand-in abslam (fake_abslam.sh), whose run of the
// variant gets the built-in mode and the overlay; a variant's repeats as draws of its RANSAC seed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tests/tools/suite/test_support.h"
#include "tools/suite/suite.h"
#include "tools/suite/system.h"

namespace abslam::suite {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const std::string kFake = std::string(ABSLAM_SOURCE_DIR) + "/tests/tools/suite/fake_abslam.sh";

fs::path TempRoot() { return testing_support::TempRoot("abslam-variants"); }
using testing_support::ErrorOf;

// A suite of root/scen (one calm scenario, made here) through the stand-in abslam: the plain ab
// and the variant in root/VARIANT.yaml (the caller writes it), one job at a time, no baseline.
SuiteOptions FakeVariantSuite(const fs::path& root, const std::string& variant) {
  fs::create_directories(root / "scen");
  std::ofstream(root / "scen" / "calm.yaml") << "name: calm\n# fake: \n";
  SuiteOptions o;
  o.inputs = {(root / "scen").string()};
  o.modes = "ab," + (root / (variant + ".yaml")).string();
  o.runner.abslam_exe = kFake;
  o.runner.report_dir = root / "rep";
  o.runner.cache_dir = root / "cache";
  o.runner.parallel = 1;
  o.no_baseline = true;
  o.duration_s = 10;
  return o;
}

TEST(Variant, InlineSettingsKeepTheirOrderAndQuoteStrings) {
  const SystemSpec s = ParseSystemFile(R"(name: ab-own-kernel
description: ab with the own KLT kernel
builtin: ab
settings:
  Flow.opencvKlt: 0
  Flow.gateRatio: 0.55
  Tracking.modeledMappingTime: 1e-1
  Viewer.note: a "quoted" word
)",
                                       "v.yaml");
  EXPECT_TRUE(s.IsBuiltin());
  EXPECT_TRUE(s.IsVariant());
  EXPECT_EQ(s.builtin_mode, "ab");
  EXPECT_TRUE(s.deterministic);
  EXPECT_EQ(s.Runs(), 1);
  EXPECT_EQ(s.Label(), "ab-own-kernel (ab with the own KLT kernel)");
  ASSERT_EQ(s.settings.size(), 4u);
  EXPECT_EQ(s.settings[0], (std::pair<std::string, std::string>{"Flow.opencvKlt", "0"}));
  EXPECT_EQ(s.settings[1].second, "0.55");
  EXPECT_EQ(s.settings[2].second, "1e-1");
  EXPECT_EQ(s.settings[3].second, R"("a \"quoted\" word")");
  // The plain built-in modes are not variants and keep their labels.
  EXPECT_FALSE(BuiltinSystem("ab")->IsVariant());
  EXPECT_EQ(BuiltinSystem("orb")->Label(), "abslam orb (ORB-SLAM3-style)");
}

TEST(Variant, TheShippedVariants) {
  const fs::path dir = fs::path(ABSLAM_SOURCE_DIR) / "systems";
  const SystemSpec own = LoadSystemFile(dir / "ab-own-kernel.yaml");
  EXPECT_TRUE(own.IsVariant());
  EXPECT_EQ(own.builtin_mode, "ab");
  EXPECT_EQ(own.settings,
            (std::vector<std::pair<std::string, std::string>>{{"Flow.opencvKlt", "0"}}));
  // The default modes over the same three draws of the RANSAC seed, to judge a variant beside.
  for (const char* mode : {"ab", "orb"}) {
    const SystemSpec draws = LoadSystemFile(dir / (std::string(mode) + "-draws.yaml"));
    EXPECT_EQ(draws.builtin_mode, mode);
    EXPECT_TRUE(draws.settings.empty());
    EXPECT_EQ(draws.Runs(), own.Runs());
    EXPECT_EQ(draws.Runs(), 3);
  }
}

TEST(Variant, SettingsFromAFileBesideTheSystemFile) {
  const fs::path root = TempRoot();
  fs::create_directories(root / "systems" / "cfg");
  WriteFileAtomic(root / "systems" / "cfg" / "lean.yaml",
                  "%YAML:1.0\n# an ORB-SLAM3 settings file\nORBextractor.nFeatures: 800\n"
                  "Flow.budget: 300\n");
  WriteFileAtomic(root / "systems" / "orb-lean.yaml",
                  "name: orb-lean\nbuiltin: orb\nsettings: cfg/lean.yaml\n");
  const SystemSpec s = LoadSystemFile(root / "systems" / "orb-lean.yaml");
  EXPECT_EQ(s.builtin_mode, "orb");
  ASSERT_EQ(s.settings.size(), 2u);
  EXPECT_EQ(s.settings[0], (std::pair<std::string, std::string>{"ORBextractor.nFeatures", "800"}));
  EXPECT_EQ(s.settings[1], (std::pair<std::string, std::string>{"Flow.budget", "300"}));
  // An empty settings file is no overlay; a missing one names the path.
  WriteFileAtomic(root / "systems" / "cfg" / "none.yaml", "%YAML:1.0\n");
  WriteFileAtomic(root / "systems" / "orb-none.yaml",
                  "name: orb-none\nbuiltin: orb\nsettings: cfg/none.yaml\n");
  EXPECT_TRUE(LoadSystemFile(root / "systems" / "orb-none.yaml").settings.empty());
  WriteFileAtomic(root / "systems" / "orb-gone.yaml",
                  "name: orb-gone\nbuiltin: orb\nsettings: cfg/gone.yaml\n");
  const std::string gone = ErrorOf([&] { LoadSystemFile(root / "systems" / "orb-gone.yaml"); });
  EXPECT_NE(gone.find("orb-gone.yaml: settings:"), std::string::npos) << gone;
  EXPECT_NE(gone.find("cfg/gone.yaml': no such file"), std::string::npos) << gone;
  fs::remove_all(root);
}

TEST(Variant, StrictKeysNameTheFileAndKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name: v\nbuiltin: fast\n", "v.yaml: builtin: 'fast' is not one of orb | ab"},
      {"name: v\nbuiltin: ab\nargv: [x]\n", "v.yaml: argv: not with builtin:"},
      {"name: v\nbuiltin: ab\ntimeout_s: 30\n", "v.yaml: timeout_s: not with builtin:"},
      {"name: v\nbuiltin: ab\nrepeats: 0\n", "v.yaml: repeats: expected a whole number"},
      {"name: v\nbuiltin: ab\nrepeats: 3\nsettings: {Tracking.seed: 2}\n",
       "v.yaml: repeats: the repeats of a variant draw Tracking.seed 0..N-1"},
      {"name: v\nbuiltin: ab\noutput: {path: t.txt}\n", "v.yaml: output: not with builtin:"},
      {"name: v\nargv: [/bin/true]\noutput: {path: t.txt}\nsettings: {Flow.budget: 3}\n",
       "v.yaml: settings: only with builtin:"},
      {"name: v\nbuiltin: ab\nsettings: [Flow.budget]\n", "v.yaml: settings: expected a mapping"},
      {"name: v\nbuiltin: ab\nsettings: {Flow.budget: [1, 2]}\n",
       "v.yaml: settings.Flow.budget: expected a number or a string"},
      {"name: v\nbuiltin: ab\nsettings: {budget: 3}\n",
       "v.yaml: settings.budget: not a settings key"},
      {"name: ab\nbuiltin: ab\n", "v.yaml: name: 'ab' is a built-in mode"},
      {"name: v\nbuiltin: ab\nsettings: {[a, b]: 1}\n", "v.yaml: settings: a key must be a name"},
      {"name: v\n{[a]: 1}: 2\n", "v.yaml: (top level): a key must be a name"},
      {"name: v\nargv: [x]\nenv: {[a]: 1}\n", "v.yaml: env: a key must be a name"},
  };
  for (const auto& c : cases) {
    const std::string& text = c.first;
    const std::string& expected = c.second;
    const std::string e = ErrorOf([&] { ParseSystemFile(text, "v.yaml"); });
    EXPECT_NE(e.find(expected), std::string::npos) << text << "\n-> " << e;
  }
}

TEST(Variant, RunSettingsPutTheOverlayAfterTheShakenCopysFeatureCount) {
  SystemSpec v = ParseSystemFile("name: v\nbuiltin: ab\nsettings: {Flow.budget: 300}\n", "v.yaml");
  const std::vector<std::pair<std::string, std::string>> shaken = {
      {"ORBextractor.nFeatures", "2000"}};
  EXPECT_EQ(RunSettingsText(v, shaken),
            "%YAML:1.0\nORBextractor.nFeatures: 2000\n# v (v.yaml)\nFlow.budget: 300\n");
  // An overlay that sets the feature count itself wins: the key is written once.
  v = ParseSystemFile("name: v\nbuiltin: ab\nsettings: {ORBextractor.nFeatures: 900}\n", "v.yaml");
  EXPECT_EQ(RunSettingsText(v, shaken), "%YAML:1.0\n# v (v.yaml)\nORBextractor.nFeatures: 900\n");
  // The plain modes: the shaken count only, or nothing at all.
  EXPECT_EQ(RunSettingsText(*BuiltinSystem("ab"), shaken),
            "%YAML:1.0\nORBextractor.nFeatures: 2000\n");
  EXPECT_EQ(RunSettingsText(*BuiltinSystem("orb"), {}), "");
}

TEST(Variant, TheOverlayIsCheckedBeforeAnyJob) {
  const fs::path root = TempRoot();
  WriteFileAtomic(root / "v.yaml", "name: v\nbuiltin: ab\nsettings: {Flow.nosuch: 1}\n");
  std::string checked;
  const SettingsCheck reject = [&](const std::string& text) {
    checked = text;
    throw InputError("Flow.nosuch: unknown key");
  };
  const std::string e = ErrorOf(
      [&] { ResolveSystems("ab," + (root / "v.yaml").string(), root, "--systems", reject); });
  EXPECT_NE(e.find((root / "v.yaml").string() + ": settings: Flow.nosuch: unknown key"),
            std::string::npos)
      << e;
  EXPECT_NE(checked.find("Flow.nosuch: 1\n"), std::string::npos) << checked;
  // A variant without an overlay (repeats alone) has nothing to check.
  WriteFileAtomic(root / "d.yaml", "name: d\nbuiltin: orb\nrepeats: 2\n");
  checked.clear();
  EXPECT_EQ(SystemNames(ResolveSystems((root / "d.yaml").string(), root, "--systems", reject)),
            (std::vector<std::string>{"d"}));
  EXPECT_EQ(checked, "");
  // Without a check (a library caller) the variant resolves and is checked when it runs.
  EXPECT_EQ(SystemNames(ResolveSystems("ab," + (root / "v.yaml").string(), root)),
            (std::vector<std::string>{"ab", "v"}));
  fs::remove_all(root);
}

TEST(Variant, ASuiteRunsTheVariantAsItsModeWithTheOverlay) {
  const fs::path root = TempRoot();
  WriteFileAtomic(root / "ab-lean.yaml",
                  "name: ab-lean\ndescription: a smaller flow budget\nbuiltin: ab\n"
                  "settings: {Flow.budget: 120}\n");
  const fs::path calls = root / "calls.txt";
  ::setenv("FAKE_CALLS", calls.c_str(), 1);
  SuiteOptions o = FakeVariantSuite(root, "ab-lean");
  int checks = 0;
  o.check_settings = [&](const std::string&) { ++checks; };
  EXPECT_EQ(RunSuite(o), 0);
  EXPECT_EQ(checks, 1);
  // Both runs are `run --mode ab`; only the variant's has a settings file, holding the overlay.
  std::ifstream in(calls);
  std::string line;
  int runs = 0, with_settings = 0;
  while (std::getline(in, line)) {
    if (line.rfind("run ", 0) != 0) continue;
    ++runs;
    EXPECT_NE(line.find(" --mode ab "), std::string::npos) << line;
    if (line.find("--settings") != std::string::npos) {
      ++with_settings;
      EXPECT_NE(line.find("ab-lean"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(runs, 2);
  EXPECT_EQ(with_settings, 1);
  const std::string settings =
      ReadFileToString(root / "rep" / "jobs" / "calm__ab-lean" / "settings.yaml");
  EXPECT_NE(settings.find("Flow.budget: 120\n"), std::string::npos) << settings;
  const json results = json::parse(ReadFileToString(root / "rep" / "results.json"));
  int variants = 0;
  for (const auto& r : results["results"]) {
    if (r.value("system", "") != "ab-lean") continue;
    ++variants;
    EXPECT_EQ(r.value("builtin", ""), "ab");
    EXPECT_EQ(r.value("label", ""), "ab-lean (a smaller flow budget)");
    EXPECT_EQ(r.value("settings", ""), "jobs/calm__ab-lean/settings.yaml");
    EXPECT_EQ(r.value("outcome", ""), "ok");
  }
  EXPECT_EQ(variants, 1);
  const std::string report = ReadFileToString(root / "rep" / "report.md");
  EXPECT_NE(report.find("ab-lean (a smaller flow budget)"), std::string::npos);
  // --resume keeps both results while the overlay is the same, and runs the variant again once
  // its settings change.
  auto runs_now = [&] {
    std::ifstream calls_in(calls);
    int n = 0;
    for (std::string l; std::getline(calls_in, l);) n += l.rfind("run ", 0) == 0 ? 1 : 0;
    return n;
  };
  o.runner.resume = true;
  EXPECT_EQ(RunSuite(o), 0);
  EXPECT_EQ(runs_now(), 2);
  WriteFileAtomic(root / "ab-lean.yaml",
                  "name: ab-lean\ndescription: a smaller flow budget\nbuiltin: ab\n"
                  "settings: {Flow.budget: 90}\n");
  EXPECT_EQ(RunSuite(o), 0);
  ::unsetenv("FAKE_CALLS");
  EXPECT_EQ(runs_now(), 3);
  EXPECT_NE(ReadFileToString(root / "rep" / "jobs" / "calm__ab-lean" / "settings.yaml")
                .find("Flow.budget: 90\n"),
            std::string::npos);
  fs::remove_all(root);
}

TEST(Variant, RepeatsDrawTheRansacSeed) {
  const fs::path root = TempRoot();
  WriteFileAtomic(root / "ab-draws.yaml",
                  "name: ab-draws\nbuiltin: ab\nrepeats: 3\nsettings: {Flow.budget: 120}\n");
  EXPECT_EQ(RunSuite(FakeVariantSuite(root, "ab-draws")), 0);
  // The plain mode runs once; the variant three times, repeat r under Tracking.seed r and the
  // overlay.
  for (int r = 0; r < 3; ++r) {
    const fs::path settings =
        root / "rep" / "jobs" / ("calm__ab-draws__r" + std::to_string(r)) / "settings.yaml";
    EXPECT_EQ(ReadFileToString(settings), "%YAML:1.0\nTracking.seed: " + std::to_string(r) +
                                              "\n# ab-draws (" + (root / "ab-draws.yaml").string() +
                                              ")\nFlow.budget: 120\n");
  }
  const json results = json::parse(ReadFileToString(root / "rep" / "results.json"));
  int plain = 0, draws = 0;
  for (const auto& r : results["results"]) {
    if (r.value("system", r.value("mode", "")) == "ab") ++plain;
    if (r.value("system", "") == "ab-draws") ++draws;
  }
  EXPECT_EQ(plain, 1);
  EXPECT_EQ(draws, 3);
  int aggregated = 0;
  for (const auto& a : results["aggregates"]) {
    if (a.value("system", "") != "ab-draws") continue;
    ++aggregated;
    EXPECT_EQ(a.value("runs", 0), 3);
  }
  EXPECT_EQ(aggregated, 1);
  fs::remove_all(root);
}

}  // namespace
}  // namespace abslam::suite
