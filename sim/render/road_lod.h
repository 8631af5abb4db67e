// Coarser copies of the road's strip meshes for distant chunks. sim/road builds the carriageway
// and the shoulders as rows of vertices across the road (one row per station s, stored as
// uv.y), with triangles joining neighbouring rows; far away its 0.5 m rows are sub-pixel slivers.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <vector>

#include "sim/render/render_types.h"

namespace abslam::sim {

// The mesh with only every row at least step_m (in uv.y) after the last kept one, plus its
// first and last rows, so that neighbouring chunks at any two levels share their boundary
// rows (no cracks). Triangles keep their column pattern and orientation. Returns an empty mesh
// when `mesh` is not such a strip (rows of equal size, each triangle joining two neighbours).
Mesh ThinRows(const Mesh& mesh, double step_m);

// ThinRows, and between the kept rows inside the mesh at most max_segments columns per run of
// quads (evenly spread). The first and last rows keep every column, joined to the next kept
// row by fans, so chunks still meet crack-free. For quad grids as sim/road writes them
// (triangles a b d, a d c per quad, row after row); anything else returns an empty mesh.
Mesh ThinGrid(const Mesh& mesh, double step_m, int max_segments);

// Adds levels 1.. (ThinRows with each of steps_m) of every mesh of the given materials to
// `scene`, groups each level-0 mesh with its copies and with the other meshes spanning the same
// stations (the carriageway and shoulders of one chunk switch together), and sets
// scene.lod_distance_m = distances_m (one per step). max_segments: per material, per level, the
// ThinGrid column limit (missing or 0: ThinRows only).
void AddRoadLevels(const std::vector<int>& materials, const std::vector<double>& steps_m,
                   const std::vector<float>& distances_m, SceneGeometry* scene,
                   const std::map<int, std::vector<int>>& max_segments = {});

// Replaces the flat ground grid of `material` (sim/road's: rows of equal y, cells split a b d,
// a d c) by chunks of chunk_cells x chunk_cells cells, each an LOD group: the cells up to level
// coarse_level - 1, from coarse_level on one fan from the chunk centre over all the chunk's
// boundary vertices (so chunks at any two levels meet crack-free). Uv stays linear in the
// position. Returns false (scene unchanged) when there is no such grid.
// covered(lo, hi): the cell [lo, hi] (x, y) is hidden under other surfaces from every view;
// such cells are left out of the fine level.
bool SplitGround(
    int material, int chunk_cells, int coarse_level, SceneGeometry* scene,
    const std::function<bool(const Eigen::Vector2f&, const Eigen::Vector2f&)>& covered = {});

// Flat strips of ground (ground_material, uv = world x, y as sim/road's ground grid) from the
// outer edge of every shoulder mesh (its first and last column) width_m further out, with the
// shoulder's rows and LOD group and level: they meet the shoulder without a gap, and with them
// the road, shoulders and strips cover the ground within width_m of the shoulders' outer edge.
void AddGroundStrips(int shoulder_material, int ground_material, float width_m,
                     SceneGeometry* scene);

}  // namespace abslam::sim
