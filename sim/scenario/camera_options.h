// Options of the camera model on top of the renderer (sim/sensors/camera_model.h): lens type
// and coefficients, the photometric chain, auto-exposure, and the camera presets. Plain data with
// range checks, so that the scenario parser fills them (camera.preset, then explicit keys) and
// the sensors module runs them. Messages name the scenario key.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace abslam::sim {

enum class LensType { kPinhole, kRadialTangential, kEquidistant };

// "pinhole" | "radtan" | "equidistant"; InputError naming `key` otherwise.
LensType ParseLensType(const std::string& name, const std::string& key);
std::string LensTypeName(LensType type);

// Camera response curve: normalised sensor value in [0, 1] -> normalised output in [0, 1].
struct ResponseCurve {
  std::string type = "gamma";  // linear | gamma | srgb | points
  double gamma = 2.2;          // gamma: out = in^(1/gamma)
  // points: (in, out) pairs from (0, 0) to (1, 1), both strictly increasing; piecewise linear.
  std::vector<std::array<double, 2>> points;
  // InputError naming camera.response... for an unknown type or a curve that is not monotonic.
  void Check() const;
  double Apply(double in) const;
  // The inverse (out -> in) by bisection; the chain's metering and pcalib.txt use it.
  double Inverse(double out) const;
};

struct PhotometricOptions {
  double irradiance_scale = 1.0;  // lens transmission and aperture: radiance -> irradiance
  double psf_sigma_px = 0.0;      // lens blur: Gaussian point spread of the irradiance, pixels
  // Vignetting V(r) = 1 + v[0] r^2 + v[1] r^4 + v[2] r^6, r = 1 at the farthest image corner
  // from the principal point; must stay in (0, 1.5] over the image.
  std::array<double, 3> vignetting{0.0, 0.0, 0.0};
  double reference_exposure_ms = 5.0;  // exposure at which radiance 1 fills the well at gain 1
  double full_well_electrons = 10000.0;
  bool shot_noise = true;  // Poisson noise of the photo-electrons (off only for tests)
  double read_noise_electrons = 0.0;
  double prnu = 0.0;            // per-pixel gain, standard deviation (fraction of 1)
  double dsnu_electrons = 0.0;  // per-pixel offset, standard deviation in electrons
  double black_level = 0.0;     // output level of no light, in 8-bit grey levels
  ResponseCurve response;
  int jpeg_quality = 0;      // 0 = no JPEG; else 1..100
  uint64_t camera_seed = 0;  // fixed-pattern noise (one camera = one pattern)
  void Check() const;
};

struct AutoExposureOptions {
  bool enabled = false;
  double target = 0.40;         // metered mean output, fraction of 255
  int lag_frames = 2;           // frames between a metering and the first frame it changes
  double speed = 0.5;           // fraction of the log2 error corrected per frame, (0, 1]
  double step_ev = 1.0 / 12.0;  // exposure x gain moves in steps of this many EV
  // No change while the frame needs less than this many EV from the current setting: a real
  // controller holds still near its target instead of stepping back and forth.
  double dead_band_ev = 0.0;
  double min_exposure_ms = 0.05;
  double max_exposure_ms = 20.0;
  double max_gain = 8.0;
  void Check() const;
};

struct CameraModelOptions {
  bool enabled = false;  // false: the renderer's own sensor model, bytes as without this stage
  LensType lens = LensType::kPinhole;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
  double render_scale = 0.0;  // LensRemapOptions::render_scale (0 = auto)
  PhotometricOptions photometric;
  AutoExposureOptions auto_exposure;
  double gain = 1.0;  // initial (and, without auto-exposure, fixed) gain
  void Check() const;
};

// A preset: camera geometry, timing and model as the YAML text of a scenario's `camera:` keys
// (without preset and mount). Values a scenario leaves out come from here; explicit keys
// override. "kitti-like" | "dashcam"; InputError naming camera.preset otherwise.
const std::string& CameraPresetYaml(const std::string& name);
std::vector<std::string> CameraPresetNames();

}  // namespace abslam::sim
