#include "sim/render/scene_description.h"

#include <yaml-cpp/yaml.h>

#include <set>

#include "slam/util/error.h"

namespace abslam::sim {
namespace fs = std::filesystem;
namespace {

void CheckKeys(const YAML::Node& node, const std::set<std::string>& allowed,
               const std::string& where, const fs::path& file) {
  Require(node.IsMap(), file.string() + ": '" + where + "' must be a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    Require(allowed.count(key) > 0, file.string() + ": unknown key '" + where + "." + key + "'");
  }
}

template <typename T>
T Get(const YAML::Node& node, const char* key, T fallback, const std::string& where,
      const fs::path& file) {
  if (!node[key]) return fallback;
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file.string() + ": wrong type for '" + where + "." + key + "'");
  }
}

}  // namespace

SceneDescription ParseSceneDescription(const fs::path& file) {
  Require(fs::is_regular_file(file), "scene description not found: '" + file.string() + "'");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  CheckKeys(root, {"name", "assets", "rows", "lamps", "clearance_m"}, "scene", file);
  SceneDescription d;
  d.clearance_m = Get<double>(root, "clearance_m", d.clearance_m, "scene", file);
  Require(!root["clearance_m"] || d.clearance_m >= 0,
          file.string() + ": 'clearance_m' expected >= 0 (metres beyond the road edge)");
  if (root["assets"]) {
    Require(root["assets"].IsMap(), file.string() + ": 'assets' must map names to files");
    for (const auto& kv : root["assets"]) {
      const std::string name = kv.first.as<std::string>();
      try {
        d.assets[name] = kv.second.IsSequence()
                             ? kv.second.as<std::vector<std::string>>()
                             : std::vector<std::string>{kv.second.as<std::string>()};
      } catch (const YAML::Exception&) {
        throw InputError(file.string() + ": 'assets." + name +
                         "' must be a mesh file or a list of them (levels of detail)");
      }
      Require(!d.assets[name].empty() && d.assets[name].size() <= 3,
              file.string() + ": 'assets." + name + "' expected 1 to 3 mesh files");
    }
  }
  if (root["rows"]) {
    Require(root["rows"].IsSequence(), file.string() + ": 'rows' must be a list");
    int i = 0;
    for (const YAML::Node& n : root["rows"]) {
      const std::string where = "rows[" + std::to_string(i++) + "]";
      CheckKeys(n,
                {"assets", "side", "offset_m", "offset_jitter_m", "spacing_m", "jitter_m",
                 "probability", "yaw_jitter_deg", "start_m", "face_road"},
                where, file);
      SceneRow r;
      r.assets = Get<std::vector<std::string>>(n, "assets", {}, where, file);
      r.side = Get<std::string>(n, "side", r.side, where, file);
      r.offset_m = Get<double>(n, "offset_m", r.offset_m, where, file);
      r.offset_jitter_m = Get<double>(n, "offset_jitter_m", r.offset_jitter_m, where, file);
      r.spacing_m = Get<double>(n, "spacing_m", r.spacing_m, where, file);
      r.jitter_m = Get<double>(n, "jitter_m", r.jitter_m, where, file);
      r.probability = Get<double>(n, "probability", r.probability, where, file);
      r.yaw_jitter_deg = Get<double>(n, "yaw_jitter_deg", r.yaw_jitter_deg, where, file);
      r.start_m = Get<double>(n, "start_m", r.start_m, where, file);
      r.face_road = Get<bool>(n, "face_road", r.face_road, where, file);
      Require(!r.assets.empty(), file.string() + ": '" + where + ".assets' is empty");
      for (const std::string& a : r.assets) {
        Require(d.assets.count(a) > 0,
                file.string() + ": '" + where + ".assets' names unknown asset '" + a + "'");
      }
      Require(r.side == "left" || r.side == "right" || r.side == "both",
              file.string() + ": '" + where + ".side' expected left | right | both");
      Require(r.spacing_m >= 0.5, file.string() + ": '" + where + ".spacing_m' expected >= 0.5");
      d.rows.push_back(r);
    }
  }
  if (root["lamps"]) {
    const YAML::Node n = root["lamps"];
    CheckKeys(n, {"asset", "spacing_m", "offset_m", "height_m", "head_out_m", "color", "range_m"},
              "lamps", file);
    SceneLamps& l = d.lamps;
    l.enabled = true;
    l.asset = Get<std::string>(n, "asset", "", "lamps", file);
    l.spacing_m = Get<double>(n, "spacing_m", l.spacing_m, "lamps", file);
    l.offset_m = Get<double>(n, "offset_m", l.offset_m, "lamps", file);
    l.height_m = Get<double>(n, "height_m", l.height_m, "lamps", file);
    l.head_out_m = Get<double>(n, "head_out_m", l.head_out_m, "lamps", file);
    l.range_m = Get<double>(n, "range_m", l.range_m, "lamps", file);
    const auto c = Get<std::vector<float>>(n, "color", {}, "lamps", file);
    if (!c.empty()) {
      Require(c.size() == 3, file.string() + ": 'lamps.color' expected [r, g, b]");
      l.color = {c[0], c[1], c[2]};
    }
    Require(l.spacing_m >= 2, file.string() + ": 'lamps.spacing_m' expected >= 2");
    Require(l.asset.empty() || d.assets.count(l.asset) > 0,
            file.string() + ": 'lamps.asset' names unknown asset '" + l.asset + "'");
  }
  return d;
}

}  // namespace abslam::sim
