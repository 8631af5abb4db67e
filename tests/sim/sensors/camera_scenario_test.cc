// Camera presets and model keys in the scenario: presets fill, explicit keys override, bad
// input names its key, the resolved YAML parses back to itself, the model runs deterministically.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "sim/scenario/scenario.h"
#include "sim/sensors/camera_model.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    const Scenario s = ParseScenario(yaml, "t.yaml");
    CameraModel model(s.camera.model,
                      PinholeCamera::FromHfov(s.camera.width, s.camera.height, s.camera.hfov_deg),
                      s.camera.exposure_ms, s.seed);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraScenario, PresetFillsAndKeysOverride) {
  const Scenario s = ParseScenario(
      "name: t\ncamera: {preset: kitti-like, fps: 20, photometric: {read_noise_electrons: 3}}\n");
  EXPECT_EQ(s.camera.preset, "kitti-like");
  EXPECT_TRUE(s.camera.model.enabled);
  EXPECT_EQ(s.camera.width, 1226);
  EXPECT_EQ(s.camera.height, 370);
  EXPECT_EQ(s.camera.fps, 20);
  EXPECT_EQ(s.camera.model.photometric.read_noise_electrons, 3.0);
  EXPECT_EQ(s.camera.model.photometric.full_well_electrons, 14000.0);  // from the preset
  EXPECT_EQ(s.camera.model.photometric.response.type, "gamma");
  EXPECT_EQ(s.camera.model.auto_exposure.step_ev, 1.0 / 16.0);
  const Scenario d = ParseScenario("name: t\ncamera: {preset: dashcam}\n");
  EXPECT_EQ(d.camera.model.lens, LensType::kRadialTangential);
  EXPECT_GT(d.camera.rolling_shutter_ms, 0.0);
  EXPECT_GT(d.camera.model.photometric.jpeg_quality, 0);
  EXPECT_TRUE(d.camera.colour);
  EXPECT_FALSE(ParseScenario("name: t\ncamera: {preset: dashcam, colour: false}\n").camera.colour);
  EXPECT_FALSE(ParseScenario("name: t\ncamera: {preset: kitti-like}\n").camera.colour);
}

TEST(CameraScenario, NoModelKeysKeepsTheRendererSensorAndItsYaml) {
  const Scenario s = ParseScenario("name: t\ncamera: {width: 320, height: 240}\n");
  EXPECT_FALSE(s.camera.model.enabled);
  EXPECT_EQ(ScenarioToYaml(s).find("photometric"), std::string::npos);
  const Scenario v = ParseScenario("name: t\ncamera: {vignetting: [-0.2]}\n");
  EXPECT_TRUE(v.camera.model.enabled);
  EXPECT_EQ(v.camera.model.photometric.vignetting[0], -0.2);
}

TEST(CameraScenario, PresetNoneIsTheRendererSensor) {
  const Scenario none = ParseScenario("name: t\ncamera: {preset: none, exposure_ms: 7}\n");
  const Scenario plain = ParseScenario("name: t\ncamera: {exposure_ms: 7}\n");
  EXPECT_FALSE(none.camera.model.enabled);
  EXPECT_EQ(none.camera.preset, "");
  EXPECT_EQ(ScenarioToYaml(none), ScenarioToYaml(plain));
  EXPECT_TRUE(
      ParseScenario("name: t\ncamera: {preset: none, jpeg_quality: 80}\n").camera.model.enabled);
}

TEST(CameraScenario, ResolvedYamlRoundTrips) {
  for (const char* yaml :
       {"name: t\ncamera: {preset: kitti-like}\n", "name: t\ncamera: {preset: dashcam}\n",
        "name: t\ncamera: {distortion: {model: radtan, render_scale: 1.5}}\n",
        "name: t\ncamera: {distortion: {model: equidistant, coeffs: [0.01, -0.002]}, "
        "response: {type: points, points: [[0, 0], [0.4, 0.6], [1, 1]]}}\n"}) {
    const Scenario a = ParseScenario(yaml);
    const std::string text = ScenarioToYaml(a);
    EXPECT_EQ(ScenarioToYaml(ParseScenario(text)), text) << yaml;
  }
}

TEST(CameraScenario, BadInputNamesTheKey) {
  EXPECT_NE(ErrorOf("name: t\ncamera: {preset: cinema}\n").find("camera.preset"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: t\ncamera: {response: {type: points, points: [[0, 0], [0.5, 0.8], "
                    "[0.7, 0.6], [1, 1]]}}\n")
                .find("camera.response.points"),
            std::string::npos);
  const std::string fold =
      ErrorOf("name: t\ncamera: {distortion: {model: radtan, coeffs: [-0.9, 0.0]}}\n");
  EXPECT_NE(fold.find("camera.distortion"), std::string::npos);
  EXPECT_NE(fold.find("monotonic"), std::string::npos);
  EXPECT_NE(ErrorOf("name: t\ncamera: {auto_exposure: {lag: 2}}\n").find("camera.auto_exposure"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: t\ncamera: {vignetting: [-2.0]}\n").find("camera.vignetting"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: t\ncamera: {distortion: {model: radtan, render_scale: big}}\n")
                .find("camera.distortion.render_scale"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: t\ncamera: {distortion: {model: radtan, render_scale: 0.2}}\n")
                .find("camera.distortion.render_scale"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: t\ncamera: {colour: sometimes}\n").find("camera.colour"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("name: t\ncamera: {preset: dashcam}\n"), "");
}

TEST(CameraScenario, ModelIsDeterministicWithEveryStageOn) {
  Scenario s = ParseScenario(
      "name: t\ncamera: {preset: dashcam, width: 320, height: 180, photometric: {prnu: 0.01}}\n");
  const PinholeCamera out = PinholeCamera::FromHfov(320, 180, s.camera.hfov_deg);
  CameraModel a(s.camera.model, out, s.camera.exposure_ms, 5),
      b(s.camera.model, out, s.camera.exposure_ms, 5);
  ASSERT_GT(a.render_camera().width / a.render_camera().fx, 320 / out.fx);  // the lens remaps
  cv::Mat render(a.render_camera().height, a.render_camera().width, CV_8U);
  cv::randu(render, 0, 255);
  for (int k = 0; k < 5; ++k) {
    const cv::Mat x = a.Process(render, k), y = b.Process(render, k);
    ASSERT_EQ(x.size(), cv::Size(320, 180));
    EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(a.exposures().size(), 5u);
  EXPECT_EQ(a.calib_camera().dist[0], s.camera.model.distortion[0]);
}

}  // namespace
}  // namespace abslam::sim
