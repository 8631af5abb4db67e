#include "slam/io/settings.h"

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "slam/io/sequence.h"
#include "slam/util/error.h"

namespace abslam {
namespace {
using namespace testing_io;

const char* kV1 = R"(%YAML:1.0
File.version: "1.0"
Camera.type: "PinHole"
Camera1.fx: 458.654
Camera1.fy: 457.296
Camera1.cx: 367.215
Camera1.cy: 248.375
Camera1.k1: -0.28340811
Camera1.k2: 0.07395907
Camera1.p1: 0.00019359
Camera1.p2: 1.76187114e-05
Camera.width: 752
Camera.height: 480
Camera.fps: 20
Camera.RGB: 1
ORBextractor.nFeatures: 1500
ORBextractor.scaleFactor: 1.3
ORBextractor.nLevels: 6
ORBextractor.iniThFAST: 22
ORBextractor.minThFAST: 8
Viewer.KeyFrameSize: 0.05
System.thFarPoints: 20.0
Flow.budget: 500
Flow.mode: "ab"
Tracking.minInliers: 12.5
)";

const char* kLegacy = R"(%YAML:1.0
Camera.fx: 517.306408
Camera.fy: 516.469215
Camera.cx: 318.643040
Camera.cy: 255.313989
Camera.k1: 0.262383
Camera.k2: -0.953104
Camera.p1: -0.005358
Camera.p2: 0.002628
Camera.k3: 1.163314
Camera.width: 640
Camera.height: 480
Camera.fps: 30.0
Camera.RGB: 1
ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7
)";

fs::path Write(const std::string& name, const std::string& text) {
  const fs::path dir = FreshDir("settings");
  WriteText(dir / name, text);
  return dir / name;
}

TEST(Settings, Version1) {
  const Settings s = LoadSettings(Write("v1.yaml", kV1));
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->fx, 458.654);
  EXPECT_EQ(s.camera->fy, 457.296);
  EXPECT_EQ(s.camera->cx, 367.215);
  EXPECT_EQ(s.camera->cy, 248.375);
  EXPECT_EQ(s.camera->dist[0], -0.28340811);
  EXPECT_EQ(s.camera->dist[1], 0.07395907);
  EXPECT_EQ(s.camera->dist[2], 0.00019359);
  EXPECT_EQ(s.camera->dist[3], 1.76187114e-05);
  EXPECT_EQ(s.camera->dist[4], 0.0);
  EXPECT_EQ(s.camera->width, 752);
  EXPECT_EQ(s.camera->height, 480);
  EXPECT_EQ(s.fps, 20.0);
  EXPECT_EQ(s.rgb, true);
  EXPECT_EQ(s.n_features, 1500);
  EXPECT_EQ(s.scale_factor, 1.3);
  EXPECT_EQ(s.n_levels, 6);
  EXPECT_EQ(s.ini_th_fast, 22);
  EXPECT_EQ(s.min_th_fast, 8);
  // Every key outside the camera and ORBextractor.* keys, for the registry's owner to judge.
  ASSERT_EQ(s.project_keys.size(), 5u);
  EXPECT_EQ(s.project_keys.at("Viewer.KeyFrameSize").type, SettingsValue::Type::kReal);
  EXPECT_EQ(s.project_keys.at("System.thFarPoints").real_value, 20.0);
  EXPECT_EQ(s.project_keys.at("Flow.budget").type, SettingsValue::Type::kInt);
  EXPECT_EQ(s.project_keys.at("Flow.budget").int_value, 500);
  EXPECT_EQ(s.project_keys.at("Flow.mode").type, SettingsValue::Type::kString);
  EXPECT_EQ(s.project_keys.at("Flow.mode").string_value, "ab");
  EXPECT_EQ(s.project_keys.at("Tracking.minInliers").type, SettingsValue::Type::kReal);
  EXPECT_EQ(s.project_keys.at("Tracking.minInliers").real_value, 12.5);

  OrbExtractorOptions options;
  options.n_features = 1;
  s.ApplyTo(&options);
  EXPECT_EQ(options.n_features, 1500);
  EXPECT_EQ(options.scale_factor, 1.3);
  EXPECT_EQ(options.n_levels, 6);
  EXPECT_EQ(options.ini_th_fast, 22);
  EXPECT_EQ(options.min_th_fast, 8);
}

TEST(Settings, LegacyKeys) {
  const Settings s = LoadSettings(Write("legacy.yaml", kLegacy));
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->fx, 517.306408);
  EXPECT_EQ(s.camera->cy, 255.313989);
  EXPECT_EQ(s.camera->dist[0], 0.262383);
  EXPECT_EQ(s.camera->dist[3], 0.002628);
  EXPECT_EQ(s.camera->dist[4], 1.163314);
  EXPECT_EQ(s.camera->width, 640);
  EXPECT_EQ(s.fps, 30.0);
  EXPECT_EQ(s.n_features, 1000);
  EXPECT_TRUE(s.project_keys.empty());
}

TEST(SettingsRegistry, ChecksTypeAndRangeNamingTheKey) {
  struct Options {
    int n = 3;
    double x = 0.5;
    bool on = true;
  };
  SettingsRegistry<Options> keys;
  keys.Int("A.n", &Options::n, 1, 10, "n")
      .Real("A.x", &Options::x, 0.0, 1.0, "x", "(")
      .Bool("A.on", &Options::on, "on");
  EXPECT_EQ(keys.Namespaces(), std::set<std::string>{"A"});
  Options o;
  SettingsValue v;
  v.type = SettingsValue::Type::kInt;
  v.int_value = 7;
  keys.Set(*keys.Find("A.n"), v, &o);
  EXPECT_EQ(o.n, 7);
  v.int_value = 11;
  try {
    keys.Set(*keys.Find("A.n"), v, &o);
    FAIL() << "11 is out of [1, 10]";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "A.n: expected an integer in [1, 10], got 11");
  }
  v.int_value = 0;  // an integer is a valid real, but 0 is outside (0, 1]
  EXPECT_THROW(keys.Set(*keys.Find("A.x"), v, &o), InputError);
  v.int_value = 1;
  keys.Set(*keys.Find("A.x"), v, &o);
  EXPECT_EQ(o.x, 1.0);
  v.int_value = 0;
  keys.Set(*keys.Find("A.on"), v, &o);
  EXPECT_FALSE(o.on);
  v.int_value = 2;
  EXPECT_THROW(keys.Set(*keys.Find("A.on"), v, &o), InputError);
  v.type = SettingsValue::Type::kReal;
  v.real_value = 2.5;
  EXPECT_THROW(keys.Set(*keys.Find("A.n"), v, &o), InputError);  // not an integer
  EXPECT_EQ(keys.Find("A.y"), nullptr);
  EXPECT_EQ(keys.Find("A.x")->info.Range(), "(0, 1]");
}

TEST(SettingsRegistry, NestReachesTheMemberStruct) {
  struct Inner {
    int k = 1;
  };
  struct Outer {
    Inner inner;
  };
  SettingsRegistry<Inner> inner;
  inner.Int("B.k", &Inner::k, 0, 5, "k");
  SettingsRegistry<Outer> outer;
  outer.Nest(&Outer::inner, inner);
  Outer o;
  SettingsValue v;
  v.int_value = 4;
  outer.Set(*outer.Find("B.k"), v, &o);
  EXPECT_EQ(o.inner.k, 4);
  EXPECT_EQ(outer.Find("B.k")->get(o), 4.0);
}

TEST(Settings, OrbSlam3KeysWeDoNotUseAreIgnoredByName) {
  EXPECT_TRUE(IsIgnoredOrbSlam3Key("Viewer.KeyFrameSize"));
  EXPECT_TRUE(IsIgnoredOrbSlam3Key("IMU.NoiseGyro"));
  EXPECT_TRUE(IsIgnoredOrbSlam3Key("System.SaveAtlasToFile"));
  EXPECT_FALSE(IsIgnoredOrbSlam3Key("System.nope"));
  EXPECT_FALSE(IsIgnoredOrbSlam3Key("Viewer"));
  EXPECT_FALSE(IsIgnoredOrbSlam3Key("Mapping.baIterations"));
}

TEST(Settings, LegacyRequiresDistortion) {
  std::string text = kLegacy;
  text.erase(text.find("Camera.p1"), std::string("Camera.p1: -0.005358\n").size());
  const fs::path path = Write("legacy.yaml", text);
  const std::string error = ErrorOf([&] { LoadSettings(path); });
  EXPECT_EQ(error, path.string() + ": Camera.p1: missing (required with the other camera keys)");
}

TEST(Settings, WrongTypesAreErrors) {
  std::string text = kV1;
  text.replace(text.find("1500"), 4, "1500.0");
  fs::path path = Write("v1.yaml", text);
  EXPECT_EQ(ErrorOf([&] { LoadSettings(path); }),
            path.string() + ": ORBextractor.nFeatures: expected an integer");

  text = kV1;
  text.replace(text.find("scaleFactor: 1.3"), 16, "scaleFactor: 2");
  path = Write("v1.yaml", text);
  EXPECT_EQ(ErrorOf([&] { LoadSettings(path); }),
            path.string() + ": ORBextractor.scaleFactor: expected a real number (e.g. 1.2)");

  text = kV1;
  text.replace(text.find("Camera.width: 752"), 17, "Camera.width: 752.5");
  path = Write("v1.yaml", text);
  EXPECT_EQ(ErrorOf([&] { LoadSettings(path); }),
            path.string() + ": Camera.width: expected an integer");

  text = kV1;
  text.replace(text.find("Camera1.fx: 458.654"), 19, "Camera1.fx: \"big\"");
  path = Write("v1.yaml", text);
  EXPECT_EQ(ErrorOf([&] { LoadSettings(path); }),
            path.string() + ": Camera1.fx: expected a real number");
}

TEST(Settings, RangesUnknownExtractorKeysAndVersion) {
  std::string text = kV1;
  text.replace(text.find("nLevels: 6"), 10, "nLevels: 0");
  fs::path path = Write("v1.yaml", text);
  std::string error = ErrorOf([&] { LoadSettings(path); });
  EXPECT_NE(error.find(path.string() + ": ORB extractor: n_levels"), std::string::npos) << error;

  path = Write("v1.yaml", std::string(kV1) + "ORBextractor.nFeature: 10\n");
  error = ErrorOf([&] { LoadSettings(path); });
  EXPECT_NE(error.find("ORBextractor.nFeature: unknown key"), std::string::npos) << error;

  text = kV1;
  text.replace(text.find("\"1.0\""), 5, "\"2.0\"");
  path = Write("v1.yaml", text);
  EXPECT_EQ(ErrorOf([&] { LoadSettings(path); }),
            path.string() + ": File.version: expected \"1.0\"");

  text = kV1;
  text.replace(text.find("\"PinHole\""), 9, "\"Fisheye\"");
  path = Write("v1.yaml", text);
  EXPECT_NE(ErrorOf([&] { LoadSettings(path); }).find("Camera.type"), std::string::npos);

  // KannalaBrandt8 needs k1..k4; the radtan file has no k3, k4.
  text = kV1;
  text.replace(text.find("\"PinHole\""), 9, "\"KannalaBrandt8\"");
  path = Write("v1.yaml", text);
  EXPECT_NE(ErrorOf([&] { LoadSettings(path); }).find("Camera1.k3"), std::string::npos);
}

TEST(Settings, KannalaBrandt8ReadsTheEquidistantModel) {
  std::string text = kV1;
  text.replace(text.find("\"PinHole\""), 9, "\"KannalaBrandt8\"");
  text.replace(text.find("Camera1.p1: 0.00019359\nCamera1.p2: 1.76187114e-05"), 49,
               "Camera1.k3: 0.01\nCamera1.k4: -0.002");
  const Settings s = LoadSettings(Write("kb8.yaml", text));
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->model, DistortionModel::kEquidistant);
  EXPECT_DOUBLE_EQ(s.camera->dist[0], -0.28340811);
  EXPECT_DOUBLE_EQ(s.camera->dist[2], 0.01);
  EXPECT_DOUBLE_EQ(s.camera->dist[3], -0.002);
}

TEST(Settings, MalformedOrMissingFileNamesIt) {
  const fs::path path = Write("broken.yaml", "%YAML:1.0\nCamera1.fx: [1, 2\nfoo: : :\n");
  const std::string error = ErrorOf([&] { LoadSettings(path); });
  EXPECT_NE(error.find(path.string()), std::string::npos) << error;
  EXPECT_THROW(LoadSettings(path), InputError);
  const std::string missing = ErrorOf([&] { LoadSettings(path.parent_path() / "nope.yaml"); });
  EXPECT_NE(missing.find("nope.yaml"), std::string::npos);
}

TEST(Settings, APlainYamlFileWithoutTheOpenCvHeaderReads) {
  const Settings s = LoadSettings(
      Write("plain.yaml", "ORBextractor.nFeatures: 2500\nTracking.modeledMappingTime: 0.05\n"));
  EXPECT_EQ(s.n_features, 2500);
  ASSERT_EQ(s.project_keys.count("Tracking.modeledMappingTime"), 1u);
  EXPECT_DOUBLE_EQ(s.project_keys.at("Tracking.modeledMappingTime").real_value, 0.05);
  EXPECT_FALSE(s.camera);
}

TEST(Settings, OnlyExtractorKeysLeaveTheCameraAlone) {
  const Settings s = LoadSettings(Write("orb.yaml", "%YAML:1.0\nORBextractor.nFeatures: 2000\n"));
  EXPECT_FALSE(s.camera);
  EXPECT_FALSE(s.fps);
  Sequence seq;
  seq.camera.fx = 100;
  seq.camera.width = 320;
  seq.camera.height = 240;
  s.ApplyTo(&seq);
  EXPECT_EQ(seq.camera.fx, 100);
  const Settings v1 = LoadSettings(Write("v1.yaml", kV1));
  v1.ApplyTo(&seq);
  EXPECT_EQ(seq.camera.fx, 458.654);
  EXPECT_EQ(seq.camera.width, 752);
  EXPECT_EQ(seq.fps, 20.0);
  EXPECT_TRUE(seq.rgb);
}

}  // namespace
}  // namespace abslam
