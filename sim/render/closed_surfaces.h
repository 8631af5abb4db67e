// Finds the triangles of a scene that lie on closed surfaces (internal to sim/render), so that
// the renderer may cull their back faces: seen from outside, the back of a closed surface is
// always hidden behind its front. Positions in metres (world), vertices welded at 0.1 mm.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace abslam::sim {

// vertices: interleaved, `stride` floats per vertex, position at 0..2 and normal at 3..5.
// Returns 1 per triangle on a closed surface: a connected set of triangles in which every edge
// is shared by exactly two triangles, traversed once each way after orienting each triangle by
// its vertex normals. Such triangles are re-wound, if needed, to be counter-clockwise seen from
// outside (positive enclosed volume); a set whose normals do not give a consistent orientation
// is left open (0) and unchanged.
// vertex_tags (optional, one per vertex): vertices are welded only with equal tags, e.g. the
// levels of detail of one object, which overlap in space but are never drawn together.
std::vector<uint8_t> OrientClosedSurfaces(const std::vector<float>& vertices, int stride,
                                          std::vector<std::array<uint32_t, 3>>* triangles,
                                          const std::vector<uint32_t>* vertex_tags = nullptr);

}  // namespace abslam::sim
