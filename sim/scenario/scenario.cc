// Strict scenario parsing: every mapping is checked against its list of keys, every scalar
// against its type and range, and each message names the key path and what was expected.
// One file over 500 lines: the parser, the range checks and the YAML writer (ScenarioToYaml,
// which must round-trip through the parser) follow the same schema key by key, so a key is
// added, checked and written in one place.
#include "sim/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Reads typed values out of one YAML mapping, remembering the key path for messages.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, std::string source,
            std::vector<std::string> allowed)
      : node_(node), path_(std::move(path)), source_(std::move(source)) {
    if (!node_.IsMap()) Fail(path_.empty() ? "the document" : path_, "a mapping of keys");
    std::set<std::string> allowed_set(allowed.begin(), allowed.end());
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!allowed_set.count(key)) {
        throw InputError(source_ + ":" + Line(kv.first) + ": unknown key '" + Key(key) +
                         "' (expected one of: " + Join(allowed) + ")");
      }
    }
  }

  std::string Key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool Has(const std::string& key) const { return bool(node_[key]); }
  YAML::Node Get(const std::string& key) const { return node_[key]; }
  const std::string& source() const { return source_; }

  double Double(const std::string& key, double value, double lo, double hi, bool lo_open = false) {
    if (!Has(key)) return value;
    const YAML::Node n = node_[key];
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      Fail(Key(key), "a number", n);
    }
    if (v < lo || v > hi || (lo_open && v == lo)) Fail(Key(key), RangeText(lo, hi, lo_open), n);
    return v;
  }

  int64_t Int(const std::string& key, int64_t value, int64_t lo, int64_t hi) {
    if (!Has(key)) return value;
    const YAML::Node n = node_[key];
    int64_t v = 0;
    if (!n.IsScalar() || !YAML::convert<int64_t>::decode(n, v)) Fail(Key(key), "an integer", n);
    if (v < lo || v > hi) {
      Fail(Key(key), "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", n);
    }
    return v;
  }

  bool Bool(const std::string& key, bool value) {
    if (!Has(key)) return value;
    const YAML::Node n = node_[key];
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) Fail(Key(key), "true or false", n);
    return v;
  }

  std::string Choice(const std::string& key, const std::string& value,
                     const std::vector<std::string>& choices) {
    if (!Has(key)) return value;
    const YAML::Node n = node_[key];
    if (!n.IsScalar()) Fail(Key(key), "one of: " + Join(choices), n);
    for (const auto& c : choices) {
      if (n.Scalar() == c) return c;
    }
    Fail(Key(key), "one of: " + Join(choices), n);
    return value;
  }

  std::string Pattern(const std::string& key, const std::string& value, const std::string& regex,
                      const std::string& expected) {
    if (!Has(key)) return value;
    const YAML::Node n = node_[key];
    if (!n.IsScalar() || !std::regex_match(n.Scalar(), std::regex(regex))) {
      Fail(Key(key), expected, n);
    }
    return n.Scalar();
  }

  [[noreturn]] void Fail(const std::string& key, const std::string& expected,
                         const YAML::Node& n = YAML::Node()) const {
    std::string got;
    if (n.IsDefined() && n.IsScalar()) got = " (got '" + n.Scalar() + "')";
    if (n.IsDefined() && n.IsSequence()) got = " (got a list)";
    if (n.IsDefined() && n.IsMap()) got = " (got a mapping)";
    const std::string where = n.IsDefined() ? source_ + ":" + Line(n) : source_;
    throw InputError(where + ": " + key + ": expected " + expected + got);
  }

  static std::string Line(const YAML::Node& n) {
    return n.Mark().line >= 0 ? std::to_string(n.Mark().line + 1) : std::string("?");
  }

 private:
  static std::string RangeText(double lo, double hi, bool lo_open) {
    std::ostringstream os;
    os << "a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    return os.str();
  }
  YAML::Node node_;
  std::string path_;
  std::string source_;
};

std::vector<Eigen::Vector2d> ParseRoute(const YAML::Node& n, const MapReader& road) {
  const std::string key = road.Key("route");
  if (!n.IsSequence()) road.Fail(key, "a list of [x, y] waypoints in metres", n);
  if (n.size() < 2)
    road.Fail(key, "at least 2 waypoints [x, y] (got " + std::to_string(n.size()) + ")", n);
  std::vector<Eigen::Vector2d> route;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string ki = key + "[" + std::to_string(i) + "]";
    const YAML::Node p = n[i];
    double x = 0, y = 0;
    if (!p.IsSequence() || p.size() != 2 || !p[0].IsScalar() || !p[1].IsScalar() ||
        !YAML::convert<double>::decode(p[0], x) || !YAML::convert<double>::decode(p[1], y) ||
        !std::isfinite(x) || !std::isfinite(y) || std::abs(x) > 1e5 || std::abs(y) > 1e5) {
      road.Fail(ki, "a waypoint [x, y] of two numbers within +-100000 m", p);
    }
    Eigen::Vector2d q(x, y);
    if (!route.empty() && (q - route.back()).norm() < 0.5) {
      road.Fail(ki, "a waypoint at least 0.5 m from the previous one", p);
    }
    route.push_back(q);
  }
  return route;
}

std::vector<BumpSpec> ParseBumps(const YAML::Node& n, const MapReader& road) {
  const std::string key = road.Key("bumps");
  std::vector<BumpSpec> bumps;
  if (n.IsNull()) return bumps;
  if (!n.IsSequence()) road.Fail(key, "a list of {at_m, height_m, length_m}", n);
  for (size_t i = 0; i < n.size(); ++i) {
    MapReader b(n[i], key + "[" + std::to_string(i) + "]", road.source(),
                {"at_m", "height_m", "length_m"});
    BumpSpec bump;
    if (!b.Has("at_m"))
      b.Fail(b.Key("at_m"), "a distance along the route in metres (required)", n[i]);
    bump.at_m = b.Double("at_m", bump.at_m, 0.0, 1e6);
    bump.height_m = b.Double("height_m", bump.height_m, 0.0, 0.5);
    bump.length_m = b.Double("length_m", bump.length_m, 0.05, 30.0);
    bumps.push_back(bump);
  }
  return bumps;
}

std::array<double, 3> ParseTriple(const MapReader& r, const std::string& key,
                                  std::array<double, 3> value) {
  if (!r.Has(key)) return value;
  const YAML::Node n = r.Get(key);
  if (!n.IsSequence() || n.size() < 1 || n.size() > 3)
    r.Fail(r.Key(key), "a list of 1 to 3 numbers", n);
  value = {0.0, 0.0, 0.0};
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], value[i]) ||
        !std::isfinite(value[i]) || std::abs(value[i]) > 10.0)
      r.Fail(r.Key(key), "a list of numbers within +-10", n);
  }
  return value;
}

// The camera model keys (camera_options.h); any of them switches the model on.
void ParseCameraModel(MapReader& r, const std::string& source, CameraModelOptions* m) {
  for (const char* key : {"distortion", "vignetting", "photometric", "response", "jpeg_quality",
                          "gain", "auto_exposure"}) {
    if (r.Has(key)) m->enabled = true;
  }
  if (r.Has("distortion")) {
    MapReader d(r.Get("distortion"), "camera.distortion", source,
                {"model", "coeffs", "render_scale"});
    if (d.Has("model")) {
      const std::string name = d.Choice("model", "", {"pinhole", "radtan", "equidistant"});
      m->lens = ParseLensType(name, "camera.distortion.model");
    }
    if (d.Has("coeffs")) {
      const YAML::Node k = d.Get("coeffs");
      const size_t want = m->lens == LensType::kEquidistant ? 4 : 5;
      if (!k.IsSequence() || k.size() < 1 || k.size() > want)
        d.Fail("camera.distortion.coeffs",
               want == 4 ? "a list of k1..k4 (equidistant)" : "a list of k1, k2, p1, p2, k3", k);
      m->distortion = {0, 0, 0, 0, 0};
      for (size_t i = 0; i < k.size(); ++i) {
        if (!k[i].IsScalar() || !YAML::convert<double>::decode(k[i], m->distortion[i]) ||
            !std::isfinite(m->distortion[i]) || std::abs(m->distortion[i]) > 10.0)
          d.Fail("camera.distortion.coeffs", "numbers within +-10", k);
      }
    }
    if (d.Has("render_scale")) {
      const YAML::Node n = d.Get("render_scale");
      double v = 0.0;
      if (n.IsScalar() && n.Scalar() == "auto") {
        m->render_scale = 0.0;
      } else if (n.IsScalar() && YAML::convert<double>::decode(n, v) && v >= 0.5 && v <= 4.0) {
        m->render_scale = v;
      } else {
        d.Fail("camera.distortion.render_scale", "auto or a number in [0.5, 4]", n);
      }
    }
  }
  PhotometricOptions& p = m->photometric;
  p.vignetting = ParseTriple(r, "vignetting", p.vignetting);
  if (r.Has("photometric")) {
    MapReader q(r.Get("photometric"), "camera.photometric", source,
                {"irradiance_scale", "psf_sigma_px", "reference_exposure_ms", "full_well_electrons",
                 "read_noise_electrons", "prnu", "dsnu_electrons", "black_level", "camera_seed"});
    p.irradiance_scale = q.Double("irradiance_scale", p.irradiance_scale, 0.0, 100.0, true);
    p.psf_sigma_px = q.Double("psf_sigma_px", p.psf_sigma_px, 0.0, 5.0);
    p.reference_exposure_ms =
        q.Double("reference_exposure_ms", p.reference_exposure_ms, 0.0, 1000.0, true);
    p.full_well_electrons = q.Double("full_well_electrons", p.full_well_electrons, 100.0, 1e6);
    p.read_noise_electrons = q.Double("read_noise_electrons", p.read_noise_electrons, 0.0, 1000.0);
    p.prnu = q.Double("prnu", p.prnu, 0.0, 0.2);
    p.dsnu_electrons = q.Double("dsnu_electrons", p.dsnu_electrons, 0.0, 1000.0);
    p.black_level = q.Double("black_level", p.black_level, 0.0, 64.0);
    p.camera_seed = uint64_t(
        q.Int("camera_seed", int64_t(p.camera_seed), 0, std::numeric_limits<int64_t>::max()));
  }
  if (r.Has("response")) {
    MapReader q(r.Get("response"), "camera.response", source, {"type", "gamma", "points"});
    p.response.type = q.Choice("type", p.response.type, {"linear", "gamma", "srgb", "points"});
    p.response.gamma = q.Double("gamma", p.response.gamma, 0.2, 5.0);
    if (q.Has("points")) {
      const YAML::Node pts = q.Get("points");
      if (!pts.IsSequence()) q.Fail("camera.response.points", "a list of [in, out] pairs", pts);
      p.response.points.clear();
      for (size_t i = 0; i < pts.size(); ++i) {
        std::array<double, 2> xy{0, 0};
        if (!pts[i].IsSequence() || pts[i].size() != 2 ||
            !YAML::convert<double>::decode(pts[i][0], xy[0]) ||
            !YAML::convert<double>::decode(pts[i][1], xy[1]))
          q.Fail("camera.response.points", "a list of [in, out] pairs of numbers", pts);
        p.response.points.push_back(xy);
      }
    }
    p.response.Check();
  }
  p.jpeg_quality = int(r.Int("jpeg_quality", p.jpeg_quality, 0, 100));
  m->gain = r.Double("gain", m->gain, 1.0, 64.0);
  if (r.Has("auto_exposure")) {
    AutoExposureOptions& a = m->auto_exposure;
    MapReader q(r.Get("auto_exposure"), "camera.auto_exposure", source,
                {"enabled", "target", "lag_frames", "speed", "step_ev", "dead_band_ev",
                 "min_exposure_ms", "max_exposure_ms", "max_gain"});
    a.enabled = q.Bool("enabled", true);
    a.target = q.Double("target", a.target, 0.02, 0.98);
    a.lag_frames = int(q.Int("lag_frames", a.lag_frames, 0, 30));
    a.speed = q.Double("speed", a.speed, 0.0, 1.0, true);
    a.step_ev = q.Double("step_ev", a.step_ev, 0.0, 2.0);
    a.dead_band_ev = q.Double("dead_band_ev", a.dead_band_ev, 0.0, 2.0);
    a.min_exposure_ms = q.Double("min_exposure_ms", a.min_exposure_ms, 0.0, 1000.0, true);
    a.max_exposure_ms = q.Double("max_exposure_ms", a.max_exposure_ms, a.min_exposure_ms, 1000.0);
    a.max_gain = q.Double("max_gain", a.max_gain, 1.0, 64.0);
  }
  if (m->enabled) m->Check();
}

void ParseCamera(const YAML::Node& n, const std::string& source, ScenarioCamera* c) {
  MapReader r(n, "camera", source,
              {"preset", "width", "height", "hfov_deg", "fps", "mount", "exposure_ms",
               "noise_sigma", "rolling_shutter_ms", "colour", "distortion", "vignetting",
               "photometric", "response", "jpeg_quality", "gain", "auto_exposure"});
  if (r.Has("preset")) {
    // "none" names the choice of no preset: the renderer's own sensor model, unless model keys
    // follow (the same as leaving the key out).
    std::vector<std::string> names = CameraPresetNames();
    names.push_back("none");
    c->preset = r.Choice("preset", "", names);
    if (c->preset == "none") {
      c->preset.clear();
    } else {
      ParseCamera(YAML::Load(CameraPresetYaml(c->preset)), "camera preset " + c->preset, c);
    }
  }
  c->width = int(r.Int("width", c->width, 16, 8192));
  c->height = int(r.Int("height", c->height, 16, 8192));
  c->hfov_deg = r.Double("hfov_deg", c->hfov_deg, 1.0, 170.0);
  c->fps = int(r.Int("fps", c->fps, 1, 240));
  if (r.Has("mount")) {
    MapReader m(r.Get("mount"), "camera.mount", source, {"forward_m", "up_m", "pitch_deg"});
    c->mount.forward_m = m.Double("forward_m", c->mount.forward_m, -10.0, 10.0);
    c->mount.up_m = m.Double("up_m", c->mount.up_m, 0.05, 10.0);
    c->mount.pitch_deg = m.Double("pitch_deg", c->mount.pitch_deg, -89.0, 89.0);
  }
  c->exposure_ms = r.Double("exposure_ms", c->exposure_ms, 0.0, 1000.0);
  if (c->exposure_ms >= 1000.0 / c->fps) {
    r.Fail(
        "camera.exposure_ms",
        "a shutter time shorter than the frame period " + std::to_string(1000.0 / c->fps) + " ms",
        r.Get("exposure_ms"));
  }
  c->noise_sigma = r.Double("noise_sigma", c->noise_sigma, 0.0, 50.0);
  c->rolling_shutter_ms =
      r.Double("rolling_shutter_ms", c->rolling_shutter_ms, 0.0, 1000.0 / c->fps);
  c->colour = r.Bool("colour", c->colour);
  ParseCameraModel(r, source, &c->model);
}

void ParseRoad(const YAML::Node& n, const std::string& source, ScenarioRoad* road) {
  MapReader r(n, "road", source,
              {"route", "closed", "width_m", "surface_grain", "roughness", "bumps"});
  if (r.Has("route")) road->route = ParseRoute(r.Get("route"), r);
  road->closed = r.Bool("closed", road->closed);
  if (road->closed && road->route.size() < 3) {
    r.Fail("road.route", "at least 3 waypoints for a closed route");
  }
  road->width_m = r.Double("width_m", road->width_m, 1.0, 50.0);
  road->surface_grain = r.Double("surface_grain", road->surface_grain, 0.0, 2.0);
  if (r.Has("roughness")) {
    MapReader g(r.Get("roughness"), "road.roughness", source, {"amplitude_m", "wavelength_m"});
    road->roughness_amplitude_m = g.Double("amplitude_m", road->roughness_amplitude_m, 0.0, 0.3);
    road->roughness_wavelength_m =
        g.Double("wavelength_m", road->roughness_wavelength_m, 0.2, 100.0);
  }
  if (r.Has("bumps")) road->bumps = ParseBumps(r.Get("bumps"), r);
  const double length = PolylineLength(road->route, road->closed);
  for (size_t i = 0; i < road->bumps.size(); ++i) {
    const BumpSpec& b = road->bumps[i];
    if (b.at_m - b.length_m / 2 < 0.0 || b.at_m + b.length_m / 2 > length) {
      std::ostringstream os;
      os << "a bump lying on the route, 0 <= at_m -+ length_m/2 <= " << length
         << " m (the route length); got at_m " << b.at_m;
      r.Fail("road.bumps[" + std::to_string(i) + "].at_m", os.str());
    }
  }
}

void ParseImu(const YAML::Node& n, const std::string& source, ScenarioImu* imu) {
  MapReader r(n, "imu", source,
              {"rate_hz", "noise", "gyro_noise_density", "gyro_random_walk", "accel_noise_density",
               "accel_random_walk"});
  imu->rate_hz = int(r.Int("rate_hz", imu->rate_hz, 10, 2000));
  imu->noise = r.Bool("noise", imu->noise);
  imu->gyro_noise_density = r.Double("gyro_noise_density", imu->gyro_noise_density, 0.0, 1.0);
  imu->gyro_random_walk = r.Double("gyro_random_walk", imu->gyro_random_walk, 0.0, 1.0);
  imu->accel_noise_density = r.Double("accel_noise_density", imu->accel_noise_density, 0.0, 10.0);
  imu->accel_random_walk = r.Double("accel_random_walk", imu->accel_random_walk, 0.0, 10.0);
}

Scenario ParseRoot(const YAML::Node& root, const std::string& source) {
  MapReader r(root, "", source,
              {"name", "seed", "duration_s", "scene", "vehicle", "camera", "road", "shake",
               "conditions", "imu"});
  Scenario s;
  if (!r.Has("name")) r.Fail("name", "a scenario name matching [a-z0-9-]+ (required)");
  s.name = r.Pattern("name", s.name, "[a-z0-9-]+", "a name matching [a-z0-9-]+");
  s.seed = uint64_t(r.Int("seed", 0, 0, std::numeric_limits<int64_t>::max()));
  s.duration_s = r.Double("duration_s", s.duration_s, 0.0, 3600.0, true);
  s.scene =
      r.Pattern("scene", s.scene, "[A-Za-z0-9_-]+", "a folder name under scenes/ ([A-Za-z0-9_-]+)");
  if (r.Has("vehicle")) {
    MapReader v(r.Get("vehicle"), "vehicle", source, {"preset", "speed_mps"});
    s.vehicle_preset = v.Choice("preset", s.vehicle_preset, {"car", "robot"});
    s.speed_mps = v.Double("speed_mps", s.speed_mps, 0.0, 40.0, true);
  }
  if (r.Has("camera")) ParseCamera(r.Get("camera"), source, &s.camera);
  if (r.Has("road")) ParseRoad(r.Get("road"), source, &s.road);
  if (r.Has("shake")) {
    MapReader k(r.Get("shake"), "shake", source, {"scale", "mount_vibration"});
    s.shake.scale = k.Double("scale", s.shake.scale, 0.0, 100.0);
    if (k.Has("mount_vibration")) {
      MapReader m(k.Get("mount_vibration"), "shake.mount_vibration", source,
                  {"amplitude_deg", "freq_hz"});
      s.shake.vibration_amplitude_deg = m.Double("amplitude_deg", 0.0, 0.0, 20.0);
      s.shake.vibration_freq_hz = m.Double("freq_hz", s.shake.vibration_freq_hz, 0.5, 100.0);
    }
  }
  if (r.Has("conditions")) {
    MapReader c(r.Get("conditions"), "conditions", source, {"time", "weather", "shadows"});
    s.time_of_day = c.Choice("time", s.time_of_day, {"day", "night"});
    s.weather = c.Choice("weather", s.weather, {"clear", "rain", "snow"});
    s.shadows = c.Bool("shadows", s.shadows);
  }
  if (r.Has("imu")) ParseImu(r.Get("imu"), source, &s.imu);
  return s;
}

void Emit(YAML::Emitter& e, const std::string& key, double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  e << YAML::Key << key << YAML::Value << os.str();
}

// The model keys, written only when the model is on (scenario.yaml of a sequence made without
// it is unchanged).
void EmitCameraModel(YAML::Emitter& e, const ScenarioCamera& c) {
  const CameraModelOptions& m = c.model;
  const PhotometricOptions& p = m.photometric;
  if (!c.preset.empty()) e << YAML::Key << "preset" << YAML::Value << c.preset;
  e << YAML::Key << "distortion" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "model" << YAML::Value << LensTypeName(m.lens);
  e << YAML::Key << "coeffs" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (size_t i = 0; i < (m.lens == LensType::kEquidistant ? 4u : 5u); ++i) {
    std::ostringstream os;
    os.precision(17);
    os << m.distortion[i];
    e << os.str();
  }
  e << YAML::EndSeq;
  if (m.render_scale == 0.0) {
    e << YAML::Key << "render_scale" << YAML::Value << "auto";
  } else {
    Emit(e, "render_scale", m.render_scale);
  }
  e << YAML::EndMap;
  e << YAML::Key << "vignetting" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : p.vignetting) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    e << os.str();
  }
  e << YAML::EndSeq;
  e << YAML::Key << "photometric" << YAML::Value << YAML::BeginMap;
  Emit(e, "irradiance_scale", p.irradiance_scale);
  Emit(e, "psf_sigma_px", p.psf_sigma_px);
  Emit(e, "reference_exposure_ms", p.reference_exposure_ms);
  Emit(e, "full_well_electrons", p.full_well_electrons);
  Emit(e, "read_noise_electrons", p.read_noise_electrons);
  Emit(e, "prnu", p.prnu);
  Emit(e, "dsnu_electrons", p.dsnu_electrons);
  Emit(e, "black_level", p.black_level);
  e << YAML::Key << "camera_seed" << YAML::Value << p.camera_seed;
  e << YAML::EndMap;
  e << YAML::Key << "response" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "type" << YAML::Value << p.response.type;
  Emit(e, "gamma", p.response.gamma);
  if (!p.response.points.empty()) {
    e << YAML::Key << "points" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& xy : p.response.points) {
      std::ostringstream a, b;
      a.precision(17);
      b.precision(17);
      a << xy[0];
      b << xy[1];
      e << YAML::Flow << YAML::BeginSeq << a.str() << b.str() << YAML::EndSeq;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  e << YAML::Key << "jpeg_quality" << YAML::Value << p.jpeg_quality;
  Emit(e, "gain", m.gain);
  const AutoExposureOptions& a = m.auto_exposure;
  e << YAML::Key << "auto_exposure" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "enabled" << YAML::Value << YAML::TrueFalseBool << a.enabled;
  Emit(e, "target", a.target);
  e << YAML::Key << "lag_frames" << YAML::Value << a.lag_frames;
  Emit(e, "speed", a.speed);
  Emit(e, "step_ev", a.step_ev);
  if (a.dead_band_ev > 0.0) Emit(e, "dead_band_ev", a.dead_band_ev);
  Emit(e, "min_exposure_ms", a.min_exposure_ms);
  Emit(e, "max_exposure_ms", a.max_exposure_ms);
  Emit(e, "max_gain", a.max_gain);
  e << YAML::EndMap;
}

}  // namespace

double PolylineLength(const std::vector<Eigen::Vector2d>& route, bool closed) {
  double length = 0.0;
  for (size_t i = 1; i < route.size(); ++i) length += (route[i] - route[i - 1]).norm();
  if (closed && route.size() > 2) length += (route.front() - route.back()).norm();
  return length;
}

void Scenario::Check() const {
  auto fail = [](const std::string& key, const std::string& what) {
    throw InputError("scenario: " + key + ": expected " + what);
  };
  if (!std::regex_match(name, std::regex("[a-z0-9-]+"))) fail("name", "a name matching [a-z0-9-]+");
  if (!(duration_s > 0.0 && duration_s <= 3600.0)) fail("duration_s", "a number in (0, 3600]");
  if (!(shake.scale >= 0.0 && shake.scale <= 100.0)) fail("shake.scale", "a number in [0, 100]");
  if (!(speed_mps > 0.0 && speed_mps <= 40.0)) fail("vehicle.speed_mps", "a number in (0, 40]");
  if (road.route.size() < 2) fail("road.route", "at least 2 waypoints");
  if (road.closed && road.route.size() < 3) fail("road.route", "at least 3 waypoints when closed");
  if (camera.fps < 1 || camera.fps > 240) fail("camera.fps", "an integer in [1, 240]");
  if (camera.exposure_ms < 0.0 || camera.exposure_ms >= 1000.0 / camera.fps) {
    fail("camera.exposure_ms", "a shutter time in [0, frame period)");
  }
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source + ": empty scenario file (expected a mapping with at least 'name')");
  Scenario s = ParseRoot(root, source);
  s.Check();
  return s;
}

Scenario LoadScenario(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) {
    throw InputError(path.string() +
                     ": cannot open the scenario file (expected a readable YAML file)");
  }
  std::ostringstream os;
  os << in.rdbuf();
  return ParseScenario(os.str(), path.string());
}

void ApplyOverrides(const ScenarioOverrides& overrides, Scenario* scenario) {
  if (overrides.shake_scale) {
    if (!(*overrides.shake_scale >= 0.0 && *overrides.shake_scale <= 100.0)) {
      throw InputError("--shake: expected a number in [0, 100]");
    }
    scenario->shake.scale = *overrides.shake_scale;
  }
  if (overrides.seed) scenario->seed = *overrides.seed;
  if (overrides.duration_s) {
    if (!(*overrides.duration_s > 0.0 && *overrides.duration_s <= 3600.0)) {
      throw InputError("--duration: expected a number of seconds in (0, 3600]");
    }
    scenario->duration_s = *overrides.duration_s;
  }
  scenario->Check();
}

std::string ScenarioToYaml(const Scenario& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  Emit(e, "duration_s", s.duration_s);
  e << YAML::Key << "scene" << YAML::Value << s.scene;
  e << YAML::Key << "vehicle" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "preset" << YAML::Value << s.vehicle_preset;
  Emit(e, "speed_mps", s.speed_mps);
  e << YAML::EndMap;
  const ScenarioCamera& c = s.camera;
  e << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "width" << YAML::Value << c.width;
  e << YAML::Key << "height" << YAML::Value << c.height;
  Emit(e, "hfov_deg", c.hfov_deg);
  e << YAML::Key << "fps" << YAML::Value << c.fps;
  e << YAML::Key << "mount" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Emit(e, "forward_m", c.mount.forward_m);
  Emit(e, "up_m", c.mount.up_m);
  Emit(e, "pitch_deg", c.mount.pitch_deg);
  e << YAML::EndMap;
  Emit(e, "exposure_ms", c.exposure_ms);
  Emit(e, "noise_sigma", c.noise_sigma);
  Emit(e, "rolling_shutter_ms", c.rolling_shutter_ms);
  // Written only when set, so that grey scenarios keep their scenario.yaml bytes.
  if (c.colour) e << YAML::Key << "colour" << YAML::Value << true;
  if (c.model.enabled) EmitCameraModel(e, c);
  e << YAML::EndMap;
  e << YAML::Key << "road" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "route" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& p : s.road.route) {
    std::ostringstream x, y;
    x.precision(17);
    y.precision(17);
    x << p.x();
    y << p.y();
    e << YAML::Flow << YAML::BeginSeq << x.str() << y.str() << YAML::EndSeq;
  }
  e << YAML::EndSeq;
  if (s.road.closed) e << YAML::Key << "closed" << YAML::Value << true;  // open routes as before
  Emit(e, "width_m", s.road.width_m);
  if (s.road.surface_grain != 1.0) Emit(e, "surface_grain", s.road.surface_grain);
  e << YAML::Key << "roughness" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Emit(e, "amplitude_m", s.road.roughness_amplitude_m);
  Emit(e, "wavelength_m", s.road.roughness_wavelength_m);
  e << YAML::EndMap;
  e << YAML::Key << "bumps" << YAML::Value << YAML::BeginSeq;
  for (const auto& b : s.road.bumps) {
    e << YAML::Flow << YAML::BeginMap;
    Emit(e, "at_m", b.at_m);
    Emit(e, "height_m", b.height_m);
    Emit(e, "length_m", b.length_m);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
  e << YAML::Key << "shake" << YAML::Value << YAML::BeginMap;
  Emit(e, "scale", s.shake.scale);
  e << YAML::Key << "mount_vibration" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Emit(e, "amplitude_deg", s.shake.vibration_amplitude_deg);
  Emit(e, "freq_hz", s.shake.vibration_freq_hz);
  e << YAML::EndMap << YAML::EndMap;
  e << YAML::Key << "conditions" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "time" << YAML::Value << s.time_of_day;
  e << YAML::Key << "weather" << YAML::Value << s.weather;
  if (s.shadows) e << YAML::Key << "shadows" << YAML::Value << YAML::TrueFalseBool << true;
  e << YAML::EndMap;
  e << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rate_hz" << YAML::Value << s.imu.rate_hz;
  e << YAML::Key << "noise" << YAML::Value << YAML::TrueFalseBool << s.imu.noise;
  Emit(e, "gyro_noise_density", s.imu.gyro_noise_density);
  Emit(e, "gyro_random_walk", s.imu.gyro_random_walk);
  Emit(e, "accel_noise_density", s.imu.accel_noise_density);
  Emit(e, "accel_random_walk", s.imu.accel_random_walk);
  e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace abslam::sim
