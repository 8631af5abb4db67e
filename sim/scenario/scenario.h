// Scenario file (docs/formats.md): the schema as plain structs with the documented defaults, a
// strict YAML parser (unknown key, wrong type, out of range -> InputError naming the key path
// and what was expected) and the resolved form written back as YAML. Units: metres, seconds,
// degrees where the key says _deg; route waypoints are ground-plane (x, y) in metres.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/scenario/camera_options.h"

namespace abslam::sim {

struct BumpSpec {
  double at_m = 40.0;      // distance along the route of the bump's crest
  double height_m = 0.08;  // crest height before shake.scale
  double length_m = 0.5;   // base length along the route (cosine hump)
};

struct CameraMount {
  double forward_m = 0.5;   // ahead of the centre of mass
  double up_m = 1.6;        // above the road, at static ride height
  double pitch_deg = -5.0;  // negative looks down
};

struct ScenarioCamera {
  int width = 640;
  int height = 480;
  double hfov_deg = 90.0;
  int fps = 30;
  CameraMount mount;
  double exposure_ms = 8.0;
  double noise_sigma = 1.0;
  double rolling_shutter_ms = 0.0;  // readout time top to bottom; 0 = global shutter
  bool colour = false;              // 8-bit BGR frames (the renderer's colour path); else grey
  // camera.preset fills the fields above and the model; explicit keys override. Without a
  // preset or any model key (distortion, vignetting, photometric, response, jpeg_quality, gain,
  // auto_exposure) the model is off and the renderer's own sensor model makes the images.
  std::string preset;
  CameraModelOptions model;
};

struct ScenarioRoad {
  std::vector<Eigen::Vector2d> route{{0.0, 0.0}, {200.0, 0.0}};
  // A closed route joins C2-smoothly back to its first waypoint; the vehicle drives round it
  // for the whole duration, and bumps[].at_m counts along one lap.
  bool closed = false;
  double width_m = 7.0;
  double roughness_amplitude_m = 0.0;  // amplitude of the equivalent sinusoid (RMS * sqrt 2)
  double roughness_wavelength_m = 2.0;
  // Contrast of the asphalt texture's fine grain (RoadGeometry::surface_grain): 1 default.
  double surface_grain = 1.0;
  std::vector<BumpSpec> bumps{BumpSpec{}};
};

struct ScenarioShake {
  double scale = 1.0;  // multiplies bump heights, roughness and mount vibration
  double vibration_amplitude_deg = 0.0;
  double vibration_freq_hz = 12.0;
};

// Extension of the scenario schema (docs/formats.md#scenario-file): the IMU written to mav0/imu0.
// Noise-free unless `noise` is set; the densities are continuous-time (Kalibr convention), defaults
// = EuRoC's ADIS16448.
struct ScenarioImu {
  int rate_hz = 200;
  bool noise = false;
  double gyro_noise_density = 1.6968e-4;  // rad/s/sqrt(Hz)
  double gyro_random_walk = 1.9393e-5;    // rad/s^2/sqrt(Hz)
  double accel_noise_density = 2.0e-3;    // m/s^2/sqrt(Hz)
  double accel_random_walk = 3.0e-3;      // m/s^3/sqrt(Hz)
};

struct Scenario {
  std::string name;  // required, [a-z0-9-]+
  uint64_t seed = 0;
  double duration_s = 20.0;
  std::string scene = "town";
  std::string vehicle_preset = "car";  // car | robot
  double speed_mps = 10.0;
  ScenarioCamera camera;
  ScenarioRoad road;
  ScenarioShake shake;
  ScenarioImu imu;
  std::string time_of_day = "day";  // day | night
  std::string weather = "clear";    // clear | rain | snow
  bool shadows = false;             // conditions.shadows: the sun casts shadows (day)

  // Range and consistency checks (the parser calls it); throws InputError naming the key.
  void Check() const;
};

struct ScenarioOverrides {
  std::optional<double> shake_scale;
  std::optional<uint64_t> seed;
  std::optional<double> duration_s;
};

// Parses YAML text. `source` names the file in messages. Throws InputError.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source = "scenario");
// Reads and parses a file; a missing or unreadable file is an InputError naming it.
Scenario LoadScenario(const std::filesystem::path& path);
// Applies command-line overrides and re-checks the result.
void ApplyOverrides(const ScenarioOverrides& overrides, Scenario* scenario);
// The resolved scenario as YAML, every key present; ParseScenario(ToYaml(s)) == s.
std::string ScenarioToYaml(const Scenario& scenario);

// Length of the waypoint polyline in metres (a lower bound of the smoothed path length).
double PolylineLength(const std::vector<Eigen::Vector2d>& route, bool closed = false);

}  // namespace abslam::sim
