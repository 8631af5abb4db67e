#include "sim/render/road_lod.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

namespace abslam::sim {

namespace {

// Rows of a strip mesh: runs of vertices with the same station (uv.y), all of one size.
// Returns false when the mesh is not made of such rows.
bool FindRows(const Mesh& mesh, size_t* rows, size_t* per_row) {
  const size_t n = mesh.positions.size();
  if (n == 0 || mesh.uvs.size() != n || mesh.normals.size() != n) return false;
  std::vector<size_t> row_start;
  for (size_t v = 0; v < n; ++v) {
    if (v == 0 || mesh.uvs[v].y() != mesh.uvs[v - 1].y()) row_start.push_back(v);
  }
  *rows = row_start.size();
  if (*rows < 2 || n % *rows != 0) return false;
  *per_row = n / *rows;
  for (size_t r = 0; r < *rows; ++r) {
    if (row_start[r] != r * *per_row) return false;
  }
  return true;
}

// Rows kept at step_m: the first, the last, and every one at least step_m after the last kept.
std::vector<size_t> KeptRows(const Mesh& mesh, size_t rows, size_t per_row, double step_m) {
  std::vector<size_t> kept = {0};
  for (size_t r = 1; r < rows; ++r) {
    const double ds =
        double(mesh.uvs[r * per_row].y()) - double(mesh.uvs[kept.back() * per_row].y());
    if (r + 1 == rows || ds >= step_m - 1e-6) kept.push_back(r);
  }
  return kept;
}

}  // namespace

Mesh ThinRows(const Mesh& mesh, double step_m) {
  size_t rows = 0, per_row = 0;
  if (!FindRows(mesh, &rows, &per_row)) return {};
  std::vector<uint8_t> keep(rows, 0);
  std::vector<size_t> next_kept(rows, rows);
  const std::vector<size_t> kept = KeptRows(mesh, rows, per_row, step_m);
  for (size_t k = 0; k < kept.size(); ++k) {
    keep[kept[k]] = 1;
    if (k + 1 < kept.size()) next_kept[kept[k]] = kept[k + 1];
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

Mesh ThinGrid(const Mesh& mesh, double step_m, int max_segments) {
  size_t rows = 0, per_row = 0;
  if (!FindRows(mesh, &rows, &per_row) || max_segments < 1) return {};
  // Column runs: the quads of the first strip; the whole mesh must be the quad grid they give
  // (triangles a b d, a d c of every quad, strip by strip), as sim/road writes it.
  std::vector<uint8_t> quad(per_row, 0);
  for (size_t i = 0; i + 5 < mesh.indices.size() && mesh.indices[i] < per_row; i += 6) {
    quad[mesh.indices[i]] = 1;
  }
  auto emit_quad = [](std::vector<uint32_t>* idx, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    idx->insert(idx->end(), {a, b, d, a, d, c});
  };
  std::vector<uint32_t> expected;
  for (size_t i = 0; i + 1 < rows; ++i) {
    for (size_t j = 0; j + 1 < per_row; ++j) {
      if (!quad[j]) continue;
      const auto a = uint32_t(i * per_row + j);
      emit_quad(&expected, a, a + 1, a + uint32_t(per_row), a + uint32_t(per_row) + 1);
    }
  }
  if (expected != mesh.indices) return {};
  // Kept columns: per run of quads at most max_segments segments, evenly spread.
  std::vector<std::pair<size_t, size_t>> segments;  // (from, to) columns
  for (size_t j = 0; j + 1 < per_row;) {
    if (!quad[j]) {
      ++j;
      continue;
    }
    size_t end = j;
    while (end + 1 < per_row && quad[end]) ++end;  // run of quads j .. end - 1
    const size_t n = end - j, target = std::min<size_t>(n, size_t(max_segments));
    for (size_t k = 0; k < target; ++k) {
      segments.emplace_back(j + (k * n + target / 2) / target,
                            j + ((k + 1) * n + target / 2) / target);
    }
    j = end;
  }
  const std::vector<size_t> kept = KeptRows(mesh, rows, per_row, step_m);
  Mesh out = mesh;
  out.indices.clear();
  for (size_t k = 0; k + 1 < kept.size(); ++k) {
    const auto ra = uint32_t(kept[k] * per_row), rb = uint32_t(kept[k + 1] * per_row);
    // The first and last rows keep every column: they are shared with the neighbouring chunks.
    const bool full_a = k == 0, full_b = k + 2 == kept.size();
    for (const auto& [c0, c1] : segments) {
      const auto ca = uint32_t(c0), cb = uint32_t(c1);
      if (full_a && full_b) {
        for (uint32_t j = ca; j < cb; ++j)
          emit_quad(&out.indices, ra + j, ra + j + 1, rb + j, rb + j + 1);
      } else if (full_a) {  // fan from the coarse row's right corner
        for (uint32_t j = ca; j < cb; ++j)
          out.indices.insert(out.indices.end(), {ra + j, ra + j + 1, rb + cb});
        out.indices.insert(out.indices.end(), {ra + ca, rb + cb, rb + ca});
      } else if (full_b) {  // fan from the coarse row's left corner
        out.indices.insert(out.indices.end(), {ra + ca, ra + cb, rb + cb});
        for (uint32_t j = ca; j < cb; ++j)
          out.indices.insert(out.indices.end(), {ra + ca, rb + j + 1, rb + j});
      } else {
        emit_quad(&out.indices, ra + ca, ra + cb, rb + ca, rb + cb);
      }
    }
  }
  return out;
}

void AddRoadLevels(const std::vector<int>& materials, const std::vector<double>& steps_m,
                   const std::vector<float>& distances_m, SceneGeometry* scene,
                   const std::map<int, std::vector<int>>& max_segments) {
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
    const auto columns = max_segments.find(scene->meshes[i].material);
    for (size_t l = 0; l < steps_m.size(); ++l) {
      const int segments =
          columns == max_segments.end() || l >= columns->second.size() ? 0 : columns->second[l];
      if (segments > 0) levels.push_back(ThinGrid(scene->meshes[i], steps_m[l], segments));
      if (segments <= 0 || levels.back().indices.empty()) {
        if (segments > 0) levels.pop_back();
        levels.push_back(ThinRows(scene->meshes[i], steps_m[l]));
      }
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

void AddGroundStrips(int shoulder_material, int ground_material, float width_m,
                     SceneGeometry* scene) {
  const size_t count = scene->meshes.size();
  for (size_t k = 0; k < count; ++k) {
    const Mesh& sh = scene->meshes[k];
    size_t rows = 0, per_row = 0;
    if (sh.material != shoulder_material || !FindRows(sh, &rows, &per_row) || per_row < 4) {
      continue;
    }
    std::vector<uint8_t> used(rows, 0);
    for (uint32_t v : sh.indices) {
      if (v % per_row == 0) used[v / per_row] = 1;
    }
    Mesh strip;
    strip.material = ground_material;
    strip.lod_group = sh.lod_group;
    strip.lod_level = sh.lod_level;
    strip.lod_count = sh.lod_count;
    std::vector<uint32_t> first_of_row(rows, 0);
    for (size_t r = 0; r < rows; ++r) {
      if (!used[r]) continue;
      first_of_row[r] = static_cast<uint32_t>(strip.positions.size());
      // Left outer edge (column 0) and right outer edge (last column), pushed outwards.
      const Eigen::Vector3f* row = &sh.positions[r * per_row];
      const Eigen::Vector3f edges[2] = {row[0], row[per_row - 1]};
      const Eigen::Vector3f inner[2] = {row[1], row[per_row - 2]};
      for (int side = 0; side < 2; ++side) {
        Eigen::Vector3f out = edges[side] - inner[side];
        out.z() = 0.f;
        out = edges[side] + width_m * out.normalized();
        out.z() = edges[side].z();
        for (const Eigen::Vector3f& p : {edges[side], out}) {
          strip.positions.push_back(p);
          strip.normals.emplace_back(0.f, 0.f, 1.f);
          strip.uvs.emplace_back(p.x(), p.y());  // as the ground grid: uv = world x, y
        }
      }
    }
    for (size_t r = 0, prev = rows; r < rows; ++r) {
      if (!used[r]) continue;
      if (prev < rows) {
        const uint32_t a = first_of_row[prev], b = first_of_row[r];
        // Left (+n side): inner, next inner, next outer, outer; right: inner, outer, ...
        strip.indices.insert(strip.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
        strip.indices.insert(strip.indices.end(), {a + 2, a + 3, b + 3, a + 2, b + 3, b + 2});
      }
      prev = r;
    }
    if (!strip.indices.empty()) scene->meshes.push_back(std::move(strip));
  }
}

bool SplitGround(
    int material, int chunk_cells, int coarse_level, SceneGeometry* scene,
    const std::function<bool(const Eigen::Vector2f&, const Eigen::Vector2f&)>& covered) {
  auto it = std::find_if(scene->meshes.begin(), scene->meshes.end(),
                         [&](const Mesh& m) { return m.material == material && m.lod_group < 0; });
  if (it == scene->meshes.end() || chunk_cells < 2) return false;
  const Mesh ground = *it;
  // The grid: rows of equal y, row-major, cells split a b d, a d c as sim/road writes it.
  const size_t n = ground.positions.size();
  if (n < 4 || ground.uvs.size() != n || ground.normals.size() != n) return false;
  size_t per_row = 1;
  while (per_row < n && ground.positions[per_row].y() == ground.positions[0].y()) ++per_row;
  if (per_row < 2 || n % per_row != 0) return false;
  const size_t nx = per_row - 1, ny = n / per_row - 1;
  std::vector<uint32_t> expected;
  for (size_t j = 0; j < ny; ++j) {
    for (size_t i = 0; i < nx; ++i) {
      const auto a = uint32_t(j * per_row + i), b = a + 1, c = a + uint32_t(per_row), d = c + 1;
      expected.insert(expected.end(), {a, b, d, a, d, c});
    }
  }
  if (expected != ground.indices) return false;
  for (size_t v = 0; v < n; ++v) {
    if (ground.positions[v].z() != ground.positions[0].z()) return false;  // flat only
  }
  const size_t ground_index = static_cast<size_t>(it - scene->meshes.begin());
  scene->meshes.erase(scene->meshes.begin() + static_cast<long>(ground_index));
  int group = 0;
  for (const Mesh& m : scene->meshes) group = std::max(group, m.lod_group + 1);
  const auto chunk = size_t(chunk_cells);
  for (size_t j0 = 0; j0 < ny; j0 += chunk) {
    for (size_t i0 = 0; i0 < nx; i0 += chunk, ++group) {
      const size_t i1 = std::min(nx, i0 + chunk), j1 = std::min(ny, j0 + chunk);
      Mesh fine;
      fine.material = material;
      for (size_t j = j0; j <= j1; ++j) {
        for (size_t i = i0; i <= i1; ++i) {
          const size_t v = j * per_row + i;
          fine.positions.push_back(ground.positions[v]);
          fine.normals.push_back(ground.normals[v]);
          fine.uvs.push_back(ground.uvs[v]);
        }
      }
      const auto w = uint32_t(i1 - i0 + 1);
      for (uint32_t j = 0; j + 1 < uint32_t(j1 - j0 + 1); ++j) {
        for (uint32_t i = 0; i + 1 < w; ++i) {
          const uint32_t a = j * w + i, b = a + 1, c = a + w, d = c + 1;
          if (covered && covered(fine.positions[a].head<2>(), fine.positions[d].head<2>()))
            continue;
          fine.indices.insert(fine.indices.end(), {a, b, d, a, d, c});
        }
      }
      // Coarse: a fan from the chunk centre over every boundary vertex of the fine grid, so
      // that it meets a neighbour at either level without T-junctions.
      Mesh coarse;
      coarse.material = material;
      const auto h = uint32_t(j1 - j0 + 1);
      std::vector<uint32_t> ring;  // counter-clockwise seen from above (x right, y up)
      for (uint32_t i = 0; i + 1 < w; ++i) ring.push_back(i);
      for (uint32_t j = 0; j + 1 < h; ++j) ring.push_back(j * w + w - 1);
      for (uint32_t i = w - 1; i > 0; --i) ring.push_back((h - 1) * w + i);
      for (uint32_t j = h - 1; j > 0; --j) ring.push_back(j * w);
      for (uint32_t v : ring) {
        coarse.positions.push_back(fine.positions[v]);
        coarse.normals.push_back(fine.normals[v]);
        coarse.uvs.push_back(fine.uvs[v]);
      }
      const Eigen::Vector3f centre = 0.5f * (fine.positions.front() + fine.positions.back());
      const Eigen::Vector2f uv_centre = 0.5f * (fine.uvs.front() + fine.uvs.back());
      coarse.positions.push_back(centre);
      coarse.normals.push_back(fine.normals.front());
      coarse.uvs.push_back(uv_centre);
      const auto k = uint32_t(ring.size());
      for (uint32_t r = 0; r < k; ++r)
        coarse.indices.insert(coarse.indices.end(), {k, r, (r + 1) % k});
      fine.lod_group = coarse.lod_group = group;
      fine.lod_level = 0;
      fine.lod_count = coarse_level;
      coarse.lod_level = coarse_level;
      coarse.lod_count = 64;
      scene->meshes.push_back(std::move(fine));
      scene->meshes.push_back(std::move(coarse));
    }
  }
  return true;
}

}  // namespace abslam::sim
