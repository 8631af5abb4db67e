// Scenario schema: defaults, strict errors that name the key path and the expected value,
// YAML syntax errors with the line, overrides, and the resolved YAML round trip.
#include <gtest/gtest.h>

#include <string>

#include "sim/scenario/scenario.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

// Message of the InputError thrown when parsing `yaml`, or "" when it parses.
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseScenario(yaml, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, DefaultsMatchSpec) {
  const Scenario s = ParseScenario("name: x\n");
  EXPECT_EQ(s.seed, 0u);
  EXPECT_DOUBLE_EQ(s.duration_s, 20.0);
  EXPECT_EQ(s.scene, "town");
  EXPECT_EQ(s.vehicle_preset, "car");
  EXPECT_DOUBLE_EQ(s.speed_mps, 10.0);
  EXPECT_EQ(s.camera.width, 640);
  EXPECT_EQ(s.camera.height, 480);
  EXPECT_DOUBLE_EQ(s.camera.hfov_deg, 90.0);
  EXPECT_EQ(s.camera.fps, 30);
  EXPECT_DOUBLE_EQ(s.camera.mount.forward_m, 0.5);
  EXPECT_DOUBLE_EQ(s.camera.mount.up_m, 1.6);
  EXPECT_DOUBLE_EQ(s.camera.mount.pitch_deg, -5.0);
  EXPECT_DOUBLE_EQ(s.camera.exposure_ms, 8.0);
  EXPECT_DOUBLE_EQ(s.camera.noise_sigma, 1.0);
  EXPECT_DOUBLE_EQ(s.camera.rolling_shutter_ms, 0.0);
  ASSERT_EQ(s.road.route.size(), 2u);
  EXPECT_DOUBLE_EQ(s.road.route[1].x(), 200.0);
  EXPECT_DOUBLE_EQ(s.road.width_m, 7.0);
  EXPECT_DOUBLE_EQ(s.road.roughness_amplitude_m, 0.0);
  EXPECT_DOUBLE_EQ(s.road.roughness_wavelength_m, 2.0);
  ASSERT_EQ(s.road.bumps.size(), 1u);
  EXPECT_DOUBLE_EQ(s.road.bumps[0].at_m, 40.0);
  EXPECT_DOUBLE_EQ(s.road.bumps[0].height_m, 0.08);
  EXPECT_DOUBLE_EQ(s.road.bumps[0].length_m, 0.5);
  EXPECT_DOUBLE_EQ(s.shake.scale, 1.0);
  EXPECT_DOUBLE_EQ(s.shake.vibration_amplitude_deg, 0.0);
  EXPECT_DOUBLE_EQ(s.shake.vibration_freq_hz, 12.0);
  EXPECT_EQ(s.time_of_day, "day");
  EXPECT_EQ(s.weather, "clear");
  EXPECT_EQ(s.imu.rate_hz, 200);
  EXPECT_FALSE(s.imu.noise);
}

TEST(Scenario, ErrorsNameTheKeyPath) {
  struct Case {
    const char* yaml;
    const char* key;
    const char* expected;
  };
  const Case cases[] = {
      {"name: x\nfoo: 1\n", "'foo'", "expected one of"},
      {"name: x\ncamera: {widht: 640}\n", "'camera.widht'", "expected one of"},
      {"name: x\ncamera: {width: abc}\n", "camera.width", "an integer"},
      {"name: x\ncamera: {fps: 29.97}\n", "camera.fps", "an integer"},
      {"name: x\ncamera: {hfov_deg: 200}\n", "camera.hfov_deg", "[1, 170]"},
      {"name: x\ncamera: {mount: {up_m: -1}}\n", "camera.mount.up_m", "a number in"},
      {"name: x\ncamera: {exposure_ms: 40}\n", "camera.exposure_ms",
       "shorter than the frame period"},
      {"name: x\nvehicle: {preset: truck}\n", "vehicle.preset", "car, robot"},
      {"name: x\nvehicle: {speed_mps: 0}\n", "vehicle.speed_mps", "(0, 40]"},
      {"name: Bad_Name\n", "name", "[a-z0-9-]+"},
      {"seed: 1\n", "name", "required"},
      {"name: x\nseed: -1\n", "seed", "an integer"},
      {"name: x\nduration_s: [1]\n", "duration_s", "a number"},
      {"name: x\nroad: {route: [[0, 0]]}\n", "road.route", "at least 2 waypoints"},
      {"name: x\nroad: {route: [[0, 0], [1, 2, 3]]}\n", "road.route[1]", "[x, y]"},
      {"name: x\nroad: {route: [[0, 0], [100, 0]], bumps: [{at_m: 10}, {at_m: 20}, {at_m: 30, "
       "height_m: 2}]}\n",
       "road.bumps[2].height_m", "[0, 0.5]"},
      {"name: x\nroad: {route: [[0, 0], [100, 0]], bumps: [{at_m: 150}]}\n", "road.bumps[0].at_m",
       "route length"},
      {"name: x\nroad: {bumps: [{height_m: 0.1}]}\n", "road.bumps[0].at_m", "required"},
      {"name: x\nroad: {bumps: [{at_m: 10, size: 1}]}\n", "'road.bumps[0].size'",
       "expected one of"},
      {"name: x\nroad: {roughness: {amplitude_m: -0.1}}\n", "road.roughness.amplitude_m",
       "a number in"},
      {"name: x\nshake: {scale: -1}\n", "shake.scale", "[0, 100]"},
      {"name: x\nshake: {mount_vibration: {freq_hz: 0}}\n", "shake.mount_vibration.freq_hz",
       "a number in"},
      {"name: x\nconditions: {weather: fog}\n", "conditions.weather", "clear, rain, snow"},
      {"name: x\nconditions: {time: dusk}\n", "conditions.time", "day, night"},
      {"name: x\nimu: {noise: maybe}\n", "imu.noise", "true or false"},
      {"name: x\nconditions: {shadows: 2}\n", "conditions.shadows", "true or false"},
      {"name: x\nroad: {surface_grain: 3}\n", "road.surface_grain", "[0, 2]"},
      {"name: x\ncamera: 5\n", "camera", "a mapping"},
  };
  for (const Case& c : cases) {
    const std::string msg = ErrorOf(c.yaml);
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.yaml << " -> " << msg;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.yaml << " -> " << msg;
    EXPECT_NE(msg.find("s.yaml"), std::string::npos) << msg;
  }
}

TEST(Scenario, SyntaxErrorGivesTheLine) {
  const std::string msg = ErrorOf("name: x\nroad:\n  route: [[0, 0], [1, 0]\n  width_m: 7\n");
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
  EXPECT_NE(msg.find("s.yaml:4:"), std::string::npos) << msg;
}

TEST(Scenario, ErrorLineOfAWrongValue) {
  const std::string msg = ErrorOf("name: x\n\ncamera:\n  width: 640\n  height: tall\n");
  EXPECT_NE(msg.find("s.yaml:5: camera.height"), std::string::npos) << msg;
}

TEST(Scenario, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadScenario("/nonexistent/scenario.yaml"), InputError);
}

TEST(Scenario, OverridesApplyAndAreChecked) {
  Scenario s = ParseScenario("name: x\nshake: {scale: 2}\n");
  ApplyOverrides({0.5, 7u, 3.0}, &s);
  EXPECT_DOUBLE_EQ(s.shake.scale, 0.5);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.duration_s, 3.0);
  EXPECT_THROW(ApplyOverrides({-1.0, {}, {}}, &s), InputError);
  EXPECT_THROW(ApplyOverrides({{}, {}, 0.0}, &s), InputError);
}

TEST(Scenario, ResolvedYamlRoundTrips) {
  const Scenario a = ParseScenario(
      "name: rt\nseed: 5\nvehicle: {preset: robot, speed_mps: 1.25}\n"
      "road: {route: [[0, 0], [30, 1.5], [60, -2]], bumps: [{at_m: 12.5, height_m: 0.031, "
      "length_m: 0.3}],"
      " roughness: {amplitude_m: 0.01, wavelength_m: 0.7}}\n"
      "shake: {scale: 1.5, mount_vibration: {amplitude_deg: 0.3, freq_hz: 15}}\n"
      "conditions: {time: night, weather: snow, shadows: true}\ncamera: {rolling_shutter_ms: 5}\n"
      "imu: {noise: true}\n");
  const std::string yaml = ScenarioToYaml(a);
  const Scenario b = ParseScenario(yaml, "resolved");
  EXPECT_EQ(ScenarioToYaml(b), yaml);
  EXPECT_EQ(b.vehicle_preset, "robot");
  EXPECT_DOUBLE_EQ(b.speed_mps, 1.25);
  ASSERT_EQ(b.road.route.size(), 3u);
  EXPECT_DOUBLE_EQ(b.road.route[1].y(), 1.5);
  EXPECT_DOUBLE_EQ(b.road.bumps[0].height_m, 0.031);
  EXPECT_DOUBLE_EQ(b.shake.vibration_amplitude_deg, 0.3);
  EXPECT_EQ(b.time_of_day, "night");
  EXPECT_DOUBLE_EQ(b.camera.rolling_shutter_ms, 5.0);
  EXPECT_TRUE(b.imu.noise);
  EXPECT_TRUE(b.shadows);
}

TEST(Scenario, RoadGrainAndShadowsDefaultOffAndParse) {
  const Scenario d = ParseScenario("name: x\n");
  EXPECT_FALSE(d.shadows);
  EXPECT_DOUBLE_EQ(d.road.surface_grain, 1.0);
  // The defaults write no key: resolved scenarios of shipped drives keep their bytes.
  EXPECT_EQ(ScenarioToYaml(d).find("surface_grain"), std::string::npos);
  EXPECT_EQ(ScenarioToYaml(d).find("shadows"), std::string::npos);
  const Scenario s =
      ParseScenario("name: x\nroad: {surface_grain: 0.35}\nconditions: {shadows: true}\n");
  EXPECT_DOUBLE_EQ(s.road.surface_grain, 0.35);
  EXPECT_TRUE(s.shadows);
  EXPECT_DOUBLE_EQ(ParseScenario(ScenarioToYaml(s), "resolved").road.surface_grain, 0.35);
}

TEST(Scenario, ShippedScenariosParse) {
  for (const char* n : {"default", "smooth-road", "sharp-turns", "low-speed-bumpy-sunny-day",
                        "low-speed-bumpy-sunny-night", "high-speed-bumps-snowy-day",
                        "high-speed-bumps-snowy-night"}) {
    const Scenario s = LoadScenario(std::string(ABSLAM_SOURCE_DIR) + "/scenarios/" + n + ".yaml");
    EXPECT_EQ(s.name, n);
    // Long enough for the duration at the cruise speed.
    EXPECT_GT(PolylineLength(s.road.route), s.duration_s * s.speed_mps) << n;
  }
  // Closed routes: 1.2-1.4 laps over the duration; bumps lie on one lap.
  for (const char* n : {"town-loop", "campus-loop"}) {
    const Scenario s = LoadScenario(std::string(ABSLAM_SOURCE_DIR) + "/scenarios/" + n + ".yaml");
    EXPECT_TRUE(s.road.closed) << n;
    const double laps = s.duration_s * s.speed_mps / PolylineLength(s.road.route, true);
    EXPECT_GT(laps, 1.2) << n;
    EXPECT_LT(laps, 1.45) << n;
  }
}

TEST(Scenario, ClosedRoute) {
  const Scenario s = ParseScenario(
      "name: c\nroad: {route: [[0, 0], [40, 0], [40, 30]], closed: true, "
      "bumps: [{at_m: 110, height_m: 0.05, length_m: 0.5}]}\n");
  EXPECT_TRUE(s.road.closed);
  EXPECT_DOUBLE_EQ(PolylineLength(s.road.route, true), 120.0);
  EXPECT_EQ(ParseScenario(ScenarioToYaml(s), "resolved").road.closed, true);
  // The closing edge counts for bumps; an open route of the same points is too short for this one.
  EXPECT_NE(ErrorOf("name: c\nroad: {route: [[0, 0], [40, 0], [40, 30]], "
                    "bumps: [{at_m: 110, height_m: 0.05, length_m: 0.5}]}\n")
                .find("road.bumps[0].at_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: c\nroad: {closed: 1.5}\n").find("road.closed"), std::string::npos);
  EXPECT_NE(ErrorOf("name: c\nroad: {route: [[0, 0], [40, 0]], closed: true}\n").find("road.route"),
            std::string::npos);
  // Open routes write no closed key (resolved scenarios of existing sequences are unchanged).
  EXPECT_EQ(ScenarioToYaml(ParseScenario("name: o\n")).find("closed"), std::string::npos);
}

}  // namespace
}  // namespace abslam::sim
