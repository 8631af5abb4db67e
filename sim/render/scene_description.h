// Internal to sim/render: scene.yaml, the description of a scene folder, parsed strictly (an
// unknown key or a wrong type is an InputError naming the file and the key path). The loader
// (scene_loader.cc) loads the assets it names and places them along the road.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace abslam::sim {

// A row of assets along one or both sides of the road.
struct SceneRow {
  std::vector<std::string> assets;
  std::string side = "both";  // left | right | both
  double offset_m = 3.0;      // from the road edge to the asset origin
  double offset_jitter_m = 0.0;
  double spacing_m = 10.0;
  double jitter_m = 0.0;
  double probability = 1.0;
  double yaw_jitter_deg = 0.0;
  double start_m = 0.0;
  bool face_road = true;  // false: back to the road (e.g. benches facing a lawn)
};

// Street lamps at a regular spacing (lit at night).
struct SceneLamps {
  bool enabled = false;
  std::string asset;
  double spacing_m = 30.0;
  double offset_m = 1.0;
  double height_m = 6.0;
  double head_out_m = 1.2;  // lamp head overhang towards the road
  Eigen::Vector3f color{60.f, 52.f, 38.f};
  double range_m = 28.0;
};

struct SceneDescription {
  // Mesh files per asset: one, or one per level of detail (SceneGeometry::lod_distance_m);
  // the last serves every further level.
  std::map<std::string, std::vector<std::string>> assets;
  std::vector<SceneRow> rows;
  SceneLamps lamps;
  // When set (>= 0): an instance is placed only if every corner of its footprint (the extent
  // of the asset below kFootprintHeightM) stays this far beyond the road edge, measured from
  // the nearest centreline sample, so that nothing a car could hit stands on the road where a
  // bend brings another part of it near. Unset: the instance's origin alone is tested.
  double clearance_m = -1.0;
};

// Height below which an asset's vertices make its footprint (lamp arms, tree crowns and
// shop signs above it may overhang the road).
constexpr float kFootprintHeightM = 2.5f;

// Levels of detail an asset may list.
constexpr int kMaxLodLevels = 16;

// Parses scenes/<name>/scene.yaml.
SceneDescription ParseSceneDescription(const std::filesystem::path& file);

}  // namespace abslam::sim
