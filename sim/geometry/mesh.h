// A triangle mesh as the road builds it and the renderer draws it. World frame: z up, metres.
// Shared by sim/road (which builds the road's meshes) and sim/render (which draws them with the
// scene's own), so neither depends on the other for it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace abslam::sim {

struct Mesh {
  std::vector<Eigen::Vector3f> positions;  // world frame
  std::vector<Eigen::Vector3f> normals;    // unit, per vertex
  std::vector<Eigen::Vector2f> uvs;        // texture coordinates (repeat wrap)
  std::vector<uint32_t> indices;           // triangles, counter-clockwise seen from outside
  int material = 0;                        // index into the drawing scene's materials
  // Level of detail: the meshes of one group (>= 0) are alternatives of one piece of surface;
  // each frame draws only those of the level its distance selects (the scene's lod_distance_m,
  // sim/render/render_types.h).
  int lod_group = -1;  // -1: always drawn
  int lod_level = 0;   // first level it is drawn at
  int lod_count = 1;   // drawn at levels lod_level .. lod_level + lod_count - 1
};

}  // namespace abslam::sim
