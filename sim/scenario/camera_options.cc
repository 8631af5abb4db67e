// Camera model options: range checks (messages name the scenario key) and the presets.
#include "sim/scenario/camera_options.h"

#include <algorithm>
#include <cmath>

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

double SrgbEncode(double x) {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

}  // namespace

LensType ParseLensType(const std::string& name, const std::string& key) {
  if (name == "pinhole" || name == "none") return LensType::kPinhole;
  if (name == "radtan") return LensType::kRadialTangential;
  if (name == "equidistant") return LensType::kEquidistant;
  throw InputError(key + ": expected pinhole, radtan or equidistant (got \"" + name + "\")");
}

std::string LensTypeName(LensType type) {
  switch (type) {
    case LensType::kRadialTangential:
      return "radtan";
    case LensType::kEquidistant:
      return "equidistant";
    default:
      return "pinhole";
  }
}

void ResponseCurve::Check() const {
  if (type == "linear" || type == "srgb") return;
  if (type == "gamma") {
    Require(gamma >= 0.2 && gamma <= 5.0, "camera.response.gamma: expected a number in [0.2, 5]");
    return;
  }
  if (type == "points") {
    Require(points.size() >= 2, "camera.response.points: expected at least 2 (in, out) pairs");
    Require(points.front()[0] == 0.0 && points.back()[0] == 1.0,
            "camera.response.points: expected inputs from 0 to 1");
    for (size_t i = 1; i < points.size(); ++i) {
      Require(points[i][0] > points[i - 1][0] && points[i][1] > points[i - 1][1],
              "camera.response.points: expected a monotonic curve (inputs and outputs strictly "
              "increasing; pair " +
                  std::to_string(i) + " is not)");
    }
    Require(points.front()[1] >= 0.0 && points.back()[1] <= 1.0,
            "camera.response.points: expected outputs in [0, 1]");
    return;
  }
  throw InputError("camera.response.type: expected linear, gamma, srgb or points (got \"" + type +
                   "\")");
}

double ResponseCurve::Apply(double in) const {
  in = std::clamp(in, 0.0, 1.0);
  if (type == "linear") return in;
  if (type == "gamma") return std::pow(in, 1.0 / gamma);
  if (type == "srgb") return SrgbEncode(in);
  for (size_t i = 1; i < points.size(); ++i) {
    if (in <= points[i][0]) {
      const double f = (in - points[i - 1][0]) / (points[i][0] - points[i - 1][0]);
      return points[i - 1][1] + f * (points[i][1] - points[i - 1][1]);
    }
  }
  return points.back()[1];
}

double ResponseCurve::Inverse(double out) const {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (Apply(mid) < out ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void PhotometricOptions::Check() const {
  Require(irradiance_scale > 0.0 && irradiance_scale <= 100.0,
          "camera.photometric.irradiance_scale: expected a number in (0, 100]");
  Require(psf_sigma_px >= 0.0 && psf_sigma_px <= 5.0,
          "camera.photometric.psf_sigma_px: expected a number in [0, 5]");
  Require(reference_exposure_ms > 0.0,
          "camera.photometric.reference_exposure_ms: expected a positive number");
  Require(full_well_electrons >= 100.0 && full_well_electrons <= 1e6,
          "camera.photometric.full_well_electrons: expected a number in [100, 1e6]");
  Require(read_noise_electrons >= 0.0 && read_noise_electrons <= 1000.0,
          "camera.photometric.read_noise_electrons: expected a number in [0, 1000]");
  Require(prnu >= 0.0 && prnu <= 0.2, "camera.photometric.prnu: expected a number in [0, 0.2]");
  Require(dsnu_electrons >= 0.0 && dsnu_electrons <= 1000.0,
          "camera.photometric.dsnu_electrons: expected a number in [0, 1000]");
  Require(black_level >= 0.0 && black_level <= 64.0,
          "camera.photometric.black_level: expected a number in [0, 64]");
  Require(jpeg_quality >= 0 && jpeg_quality <= 100,
          "camera.jpeg_quality: expected 0 (off) or 1..100");
  // V(r) over r in [0, 1] must stay positive and at most 1.5.
  for (int i = 0; i <= 100; ++i) {
    const double r2 = (i / 100.0) * (i / 100.0);
    const double v = 1.0 + r2 * (vignetting[0] + r2 * (vignetting[1] + r2 * vignetting[2]));
    Require(v > 0.0 && v <= 1.5,
            "camera.vignetting: expected a polynomial that stays in (0, 1.5] over the image");
  }
  response.Check();
}

void AutoExposureOptions::Check() const {
  Require(target > 0.02 && target < 0.98, "camera.auto_exposure.target: expected (0.02, 0.98)");
  Require(lag_frames >= 0 && lag_frames <= 30, "camera.auto_exposure.lag_frames: expected 0..30");
  Require(speed > 0.0 && speed <= 1.0, "camera.auto_exposure.speed: expected (0, 1]");
  Require(step_ev >= 0.0 && step_ev <= 2.0, "camera.auto_exposure.step_ev: expected [0, 2]");
  Require(dead_band_ev >= 0.0 && dead_band_ev <= 2.0,
          "camera.auto_exposure.dead_band_ev: expected [0, 2]");
  Require(min_exposure_ms > 0.0 && max_exposure_ms >= min_exposure_ms,
          "camera.auto_exposure.max_exposure_ms: expected >= min_exposure_ms > 0");
  Require(max_gain >= 1.0 && max_gain <= 64.0, "camera.auto_exposure.max_gain: expected [1, 64]");
}

void CameraModelOptions::Check() const {
  Require(render_scale == 0.0 || (render_scale >= 0.5 && render_scale <= 4.0),
          "camera.distortion.render_scale: expected auto or a number in [0.5, 4]");
  photometric.Check();
  auto_exposure.Check();
  Require(gain >= 1.0 && gain <= 64.0, "camera.gain: expected a number in [1, 64]");
}

std::vector<std::string> CameraPresetNames() { return {"kitti-like", "dashcam"}; }

const std::string& CameraPresetYaml(const std::string& name) {
  // Each preset is a `camera:` mapping in the scenario's own keys: the scenario reader parses
  // it with the same range checks before the scenario's explicit keys override it.
  //
  // kitti-like: KITTI's left grey camera (Point Grey Flea2, rectified): 1226x370, fx 707 px,
  // 10 Hz, global shutter; the noise, response and falloff figures are fitted to the KITTI clip
  // by `abslam realism` (docs/camera.md). hfov_deg is 2 atan(613 / 707.09).
  //
  // dashcam: a consumer dash camera: 1280x720 colour, wide angle with barrel distortion,
  // rolling shutter, sRGB response, JPEG.
  static const std::vector<std::pair<std::string, std::string>> kPresets = {
      {"kitti-like",
       "width: 1226\n"
       "height: 370\n"
       "hfov_deg: 81.85\n"
       "fps: 10\n"
       "exposure_ms: 2.0\n"
       "vignetting: [-0.2, 0.0, 0.0]\n"
       "photometric: {full_well_electrons: 14000.0, read_noise_electrons: 3.0, prnu: 0.004,\n"
       "              dsnu_electrons: 2.0, psf_sigma_px: 0.35, reference_exposure_ms: 2.0}\n"
       "response: {type: gamma, gamma: 1.25}\n"
       "auto_exposure: {target: 0.36, lag_frames: 1, speed: 0.3, step_ev: 0.0625,\n"
       "                dead_band_ev: 0.3, max_exposure_ms: 8.0}\n"},
      {"dashcam",
       "width: 1280\n"
       "height: 720\n"
       "hfov_deg: 110.0\n"
       "fps: 30\n"
       "exposure_ms: 4.0\n"
       "rolling_shutter_ms: 25.0\n"
       "colour: true\n"
       "distortion: {model: radtan, coeffs: [-0.30, 0.09, 0.0005, -0.0003, 0.0]}\n"
       "vignetting: [-0.45, 0.1, 0.0]\n"
       "photometric: {full_well_electrons: 4000.0, read_noise_electrons: 6.0, prnu: 0.01,\n"
       "              dsnu_electrons: 3.0, reference_exposure_ms: 4.0}\n"
       "response: {type: srgb}\n"
       "jpeg_quality: 85\n"
       "auto_exposure: {target: 0.42, lag_frames: 3, speed: 0.35, step_ev: 0.125,\n"
       "                max_exposure_ms: 16.0}\n"},
  };
  for (const auto& [preset, yaml] : kPresets)
    if (preset == name) return yaml;
  std::string names;
  for (const auto& n : CameraPresetNames()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("camera.preset: expected one of " + names + " (got \"" + name + "\")");
}

}  // namespace abslam::sim
