// The settings registry of SystemOptions: strict project namespaces, ORB-SLAM3 keys accepted and
// ignored, range checks naming the key, every default inside its range, the resolved listing,
// and docs/settings.md up to date with the registry.
#include "slam/system/settings_keys.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "slam/util/error.h"

namespace abslam {
namespace {

namespace fs = std::filesystem;

Sequence SmallSequence() {
  Sequence seq;
  seq.camera = PinholeCamera::FromHfov(640, 480, 90.0);
  seq.fps = 30.0;
  return seq;
}

// ctest runs each test in its own process, several at once: the name carries the process id and
// a per-process count so that no two loads share a file.
Settings Load(const std::string& body) {
  static int count = 0;
  const fs::path path =
      fs::temp_directory_path() / ("abslam-settings-keys-" + std::to_string(::getpid()) + "-" +
                                   std::to_string(count++) + ".yaml");
  std::ofstream(path) << "%YAML:1.0\n" << body << "\n";
  Settings s = LoadSettings(path);
  fs::remove(path);
  return s;
}

// The InputError message of MakeSystemOptions for a settings file, "" when it passes.
std::string ErrorOf(const std::string& body) {
  const Settings s = Load(body);
  try {
    MakeSystemOptions(SmallSequence(), &s, true);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SettingsKeys, UnknownKeysOfProjectNamespacesAndBadRangesNameTheKey) {
  EXPECT_NE(ErrorOf("Mapping.bogusKey: 1").find("Mapping.bogusKey: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("System.nope: 2").find("System.nope: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf("Flow.nope: 2").find("Flow.nope: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf("Tracking.nope: 2").find("Tracking.nope: unknown key"), std::string::npos);
  EXPECT_EQ(ErrorOf("Mapping.baIterations: -1"),
            "Mapping.baIterations: expected an integer >= 1, got -1");
  EXPECT_EQ(ErrorOf("Flow.gateRatio: 1.5"), "Flow.gateRatio: expected a number in [0, 1], got 1.5");
  EXPECT_EQ(ErrorOf("Flow.budget: 1.5"), "Flow.budget: expected an integer");
  EXPECT_EQ(ErrorOf("Flow.onDemand: \"yes\""), "Flow.onDemand: expected an integer");
}

TEST(SettingsKeys, OrbSlam3KeysAreAcceptedAndIgnored) {
  EXPECT_EQ(ErrorOf("Viewer.KeyFrameSize: 0.05"), "");
  EXPECT_EQ(ErrorOf("System.thFarPoints: 20.0"), "");
  EXPECT_EQ(ErrorOf("System.SaveAtlasToFile: \"atlas\""), "");
  EXPECT_EQ(ErrorOf("IMU.Frequency: 200.0"), "");
}

TEST(SettingsKeys, FileValuesReachTheirMembers) {
  const Settings s = Load(
      "Mapping.baIterations: 3\nSystem.queueCapacity: 7\nFlow.globalShiftMinResponse: 0.4\n"
      "Flow.gateMin: 12\nFlow.recover: 0\nTracking.seed: 9");
  const SystemOptions o = MakeSystemOptions(SmallSequence(), &s, true);
  EXPECT_EQ(o.mapping.ba_iterations, 3);
  EXPECT_EQ(o.queue_capacity, 7);
  EXPECT_EQ(o.tracking.flow.global_shift_min_response, 0.4);
  EXPECT_EQ(o.tracking.flow_path.gate.min, 12);
  EXPECT_FALSE(o.tracking.recovery.enabled);
  EXPECT_EQ(o.tracking.seed, 9u);
  const std::string listing = ResolvedSettingsText(o, &s);
  EXPECT_NE(listing.find("Mapping.baIterations                3           file"), std::string::npos)
      << listing;
  EXPECT_NE(listing.find("Mapping.redundancy                  0.9         default"),
            std::string::npos)
      << listing;
}

TEST(SettingsKeys, EveryNamespaceIsStrictAndEveryDefaultIsInItsRange) {
  const auto& keys = SystemKeys();
  const std::set<std::string> expected = {"Flow", "Loop", "Mapping", "System", "Tracking"};
  EXPECT_EQ(keys.Namespaces(), expected);
  const SystemOptions o = MakeSystemOptions(SmallSequence(), nullptr, true);
  std::set<std::string> seen;
  for (const auto& e : keys.entries()) {
    EXPECT_TRUE(seen.insert(e.info.key).second) << e.info.key << " registered twice";
    SettingsValue v;
    const double d = e.get(o);
    if (e.info.type == SettingInfo::Type::kReal) {
      v.type = SettingsValue::Type::kReal;
      v.real_value = d;
    } else {
      v.int_value = static_cast<int>(d);
    }
    EXPECT_NO_THROW(CheckedSettingValue(e.info, v)) << e.info.key;
    EXPECT_FALSE(e.info.doc.empty()) << e.info.key;
  }
  EXPECT_GE(keys.entries().size(), 50u);
}

TEST(SettingsKeys, DocsSettingsMdIsGeneratedFromTheRegistry) {
  const fs::path doc = fs::path(ABSLAM_SOURCE_DIR) / "docs" / "settings.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc << " is missing: abslam run --settings-doc > docs/settings.md";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), SettingsMarkdown())
      << "docs/settings.md is stale: abslam run --settings-doc > docs/settings.md";
}

}  // namespace
}  // namespace abslam
