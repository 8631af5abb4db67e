// Scene folders (scenes/<name>/scene.yaml + meshes + textures): strict parsing of the
// description, assimp loading of the assets, and seeded placement of objects along the road
// centreline. World frame z up, metres; assets are authored with z up, +x along the road side.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "sim/render/appearance.h"
#include "sim/render/render_types.h"
#include "sim/render/scene_renderer.h"

namespace abslam::sim {

struct PlacedScene {
  SceneGeometry geometry;         // objects only (no road)
  std::vector<PointLight> lamps;  // street lamps (used at night)
};

// Assets listed with several mesh files get one LOD group per instance (levels as in the
// SceneGeometry::lod_distance_m of the scene they are appended to).
// Throws InputError naming the file for a missing folder/description, an unknown key, a broken
// mesh or a missing texture.
PlacedScene LoadAndPlaceScene(const std::filesystem::path& scene_dir, const RoadGeometry& road,
                              const Appearance& appearance, uint64_t seed);
// The same with the road asked for (road() may block) only after the mesh files are loaded.
PlacedScene LoadAndPlaceScene(const std::filesystem::path& scene_dir,
                              const std::function<const RoadGeometry&()>& road,
                              const Appearance& appearance, uint64_t seed);

// Appends `src` to `dst`, re-indexing materials, textures and LOD groups (the LOD distances
// are dst's, or src's when dst has none).
void AppendGeometry(const SceneGeometry& src, SceneGeometry& dst);

}  // namespace abslam::sim
