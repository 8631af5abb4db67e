#include "sim/render/closed_surfaces.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numeric>

namespace abslam::sim {
namespace {

struct Edge {
  uint64_t key = 0;
  uint32_t count = 0;   // 0: empty slot of the table
  int32_t forward = 0;  // traversals a -> b (a < b) minus b -> a
  uint32_t triangle = 0;
};

struct WeldSlot {
  uint64_t key = 0;
  uint32_t id = 0;
  uint32_t used = 0;
};

// Open addressing with linear probing over a power-of-two table of at least 2 x `entries`
// slots (so never full): a node-based std::unordered_map costs a noticeable part of the scene
// set-up here, which is on the critical path before the first frame.
size_t TableSize(size_t entries) {
  size_t size = 16;
  while (size < 2 * entries) size *= 2;
  return size;
}

size_t Slot(uint64_t key, size_t mask) {
  key ^= key >> 33;
  key *= 0xff51afd7ed558ccdull;
  key ^= key >> 33;
  return static_cast<size_t>(key) & mask;
}

uint32_t Find(std::vector<uint32_t>& parent, uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

std::vector<uint8_t> OrientClosedSurfaces(const std::vector<float>& vertices, int stride,
                                          std::vector<std::array<uint32_t, 3>>* triangles,
                                          const std::vector<uint32_t>* vertex_tags) {
  std::vector<std::array<uint32_t, 3>>& tris = *triangles;
  const size_t num_vertices = vertices.size() / size_t(stride);
  auto pos = [&](uint32_t v) {
    return Eigen::Vector3f(vertices[size_t(stride) * v], vertices[size_t(stride) * v + 1],
                           vertices[size_t(stride) * v + 2]);
  };
  auto normal = [&](uint32_t v) {
    return Eigen::Vector3f(vertices[size_t(stride) * v + 3], vertices[size_t(stride) * v + 4],
                           vertices[size_t(stride) * v + 5]);
  };
  // Weld vertices by position.
  std::vector<uint32_t> weld(num_vertices);
  {
    std::vector<WeldSlot> ids(TableSize(num_vertices));
    const size_t mask = ids.size() - 1;
    uint32_t next_id = 0;
    for (size_t v = 0; v < num_vertices; ++v) {
      const Eigen::Vector3f p = pos(uint32_t(v));
      uint64_t key = 1469598103934665603ull;
      if (vertex_tags != nullptr) key = (key ^ (*vertex_tags)[v]) * 1099511628211ull;
      for (int k = 0; k < 3; ++k) {
        key = (key ^ uint64_t(int64_t(std::llround(p[k] * 1e4)))) * 1099511628211ull;
      }
      size_t i = Slot(key, mask);
      while (ids[i].used && ids[i].key != key) i = (i + 1) & mask;
      if (!ids[i].used) ids[i] = {key, next_id++, 1u};
      weld[v] = ids[i].id;
    }
  }
  const uint32_t n = static_cast<uint32_t>(tris.size());
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<uint8_t> open(n, 0);
  // Orient every triangle by its vertex normals first, then check the edges.
  std::vector<std::array<uint32_t, 3>> oriented = tris;
  for (uint32_t t = 0; t < n; ++t) {
    auto& v = oriented[t];
    const Eigen::Vector3f g = (pos(v[1]) - pos(v[0])).cross(pos(v[2]) - pos(v[0]));
    const Eigen::Vector3f nsum = normal(v[0]) + normal(v[1]) + normal(v[2]);
    if (g.dot(nsum) < 0.f) std::swap(v[1], v[2]);
    if (weld[v[0]] == weld[v[1]] || weld[v[1]] == weld[v[2]] || weld[v[0]] == weld[v[2]] ||
        g.squaredNorm() == 0.f) {
      open[t] = 1;
    }
  }
  std::vector<Edge> edges(TableSize(size_t(n) * 2));  // at most 3n edges: load <= 0.75
  const size_t edge_mask = edges.size() - 1;
  for (uint32_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = weld[oriented[t][k]], b = weld[oriented[t][(k + 1) % 3]];
      if (a == b) continue;
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      size_t i = Slot(key, edge_mask);
      while (edges[i].count > 0 && edges[i].key != key) i = (i + 1) & edge_mask;
      Edge& e = edges[i];
      e.key = key;
      if (e.count > 0) parent[Find(parent, t)] = Find(parent, e.triangle);
      e.triangle = t;
      ++e.count;
      e.forward += a < b ? 1 : -1;
    }
  }
  std::vector<uint8_t> component_open(n, 0);
  for (uint32_t t = 0; t < n; ++t) {
    if (open[t]) component_open[Find(parent, t)] = 1;
  }
  for (const Edge& e : edges) {
    if (e.count == 0) continue;
    if (e.count != 2 || e.forward != 0) component_open[Find(parent, e.triangle)] = 1;
  }
  // Outward orientation from the geometry: the enclosed volume must come out positive (vertex
  // normals may all point inwards on a consistently wound surface).
  std::vector<double> volume(n, 0.0);
  for (uint32_t t = 0; t < n; ++t) {
    const uint32_t c = Find(parent, t);
    if (component_open[c]) continue;
    const auto& v = oriented[t];
    volume[c] += double(pos(v[0]).dot(pos(v[1]).cross(pos(v[2]))));
  }
  std::vector<uint8_t> closed(n, 0);
  for (uint32_t t = 0; t < n; ++t) {
    const uint32_t c = Find(parent, t);
    if (component_open[c] || volume[c] == 0.0) continue;
    closed[t] = 1;
    tris[t] = oriented[t];
    if (volume[c] < 0.0) std::swap(tris[t][1], tris[t][2]);
  }
  return closed;
}

}  // namespace abslam::sim
