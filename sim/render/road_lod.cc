#include "sim/render/road_lod.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

namespace abslam::sim {

Mesh ThinRows(const Mesh& mesh, double step_m) {
  const size_t n = mesh.positions.size();
  if (n == 0 || mesh.uvs.size() != n || mesh.normals.size() != n) return {};
  // Rows: runs of vertices with the same station.
  std::vector<size_t> row_start;
  for (size_t v = 0; v < n; ++v) {
    if (v == 0 || mesh.uvs[v].y() != mesh.uvs[v - 1].y()) row_start.push_back(v);
  }
  const size_t rows = row_start.size();
  if (rows < 2 || n % rows != 0) return {};
  const size_t per_row = n / rows;
  for (size_t r = 0; r < rows; ++r) {
    if (row_start[r] != r * per_row) return {};
  }
  std::vector<uint8_t> keep(rows, 0);
  std::vector<size_t> next_kept(rows, rows);
  keep[0] = 1;
  for (size_t r = 1, last = 0; r < rows; ++r) {
    const double ds = double(mesh.uvs[r * per_row].y()) - double(mesh.uvs[last * per_row].y());
    if (r + 1 == rows || ds >= step_m - 1e-6) {
      keep[r] = 1;
      next_kept[last] = r;
      last = r;
    }
  }
  Mesh out = mesh;
  out.indices.clear();
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    size_t lo = rows, hi = 0;
    for (int k = 0; k < 3; ++k) {
      const size_t r = mesh.indices[i + k] / per_row;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    if (hi != lo + 1) return {};  // not a strip between neighbouring rows
    if (!keep[lo]) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[i + k];
      const size_t r = v / per_row;
      out.indices.push_back(r == lo ? v
                                    : static_cast<uint32_t>(next_kept[lo] * per_row + v % per_row));
    }
  }
  return out;
}

void AddRoadLevels(const std::vector<int>& materials, const std::vector<double>& steps_m,
                   const std::vector<float>& distances_m, SceneGeometry* scene) {
  if (steps_m.size() != distances_m.size()) {
    throw std::invalid_argument("AddRoadLevels: one distance per step");
  }
  std::map<std::pair<float, float>, int> group_of_span;  // (first, last station) -> group
  const size_t count = scene->meshes.size();
  for (size_t i = 0; i < count; ++i) {
    if (std::find(materials.begin(), materials.end(), scene->meshes[i].material) ==
        materials.end()) {
      continue;
    }
    std::vector<Mesh> levels;
    for (double step : steps_m) {
      levels.push_back(ThinRows(scene->meshes[i], step));
      if (levels.back().indices.empty()) break;
    }
    if (levels.size() != steps_m.size() || levels.back().indices.empty()) continue;
    Mesh& base = scene->meshes[i];
    const std::pair<float, float> span(base.uvs.front().y(), base.uvs.back().y());
    const int group =
        group_of_span.emplace(span, static_cast<int>(group_of_span.size())).first->second;
    base.lod_group = group;
    base.lod_level = 0;
    for (size_t l = 0; l < levels.size(); ++l) {
      levels[l].lod_group = group;
      levels[l].lod_level = static_cast<int>(l) + 1;
      scene->meshes.push_back(std::move(levels[l]));
    }
  }
  scene->lod_distance_m = distances_m;
}

}  // namespace abslam::sim
