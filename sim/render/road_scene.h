// The road as a drawable scene: procedural textures and materials for the RoadMaterial slots,
// the road's meshes, and the levels of detail and ground cells that keep distant road cheap to
// draw (road_lod.h).
#pragma once

#include <cstdint>

#include "sim/geometry/road_geometry.h"
#include "sim/render/render_types.h"

namespace abslam::sim {

// Scene of the road alone; throws InputError for a mesh whose material is not a RoadMaterial.
SceneGeometry RoadScene(const RoadGeometry& road, uint64_t seed);

}  // namespace abslam::sim
