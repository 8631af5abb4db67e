// Scene upload of the renderer: meshes sorted into draw batches (material rank, closed-surface
// culling, 32 m cells for frustum and distance culling, LOD groups), vertex and index buffers.
// Prepare does the CPU part once (shared by the render lanes), Upload the GL part.
#include "sim/render/gl_renderer.h"

#include <ctime>
#include <future>

#include "sim/render/gl_renderer_impl.h"

namespace abslam::sim {

using render_detail::Batch;
using render_detail::kCellM;

std::shared_ptr<const PreparedScene> GlRenderer::Prepare(const SceneGeometry& scene, bool grey) {
  auto prepared = std::make_shared<PreparedScene>();
  PreparedScene& d = *prepared;
  d.materials = scene.materials;
  if (d.materials.empty()) d.materials.emplace_back();
  // Textures (grey conversion, mipmaps) on a thread of their own beside the geometry below.
  std::future<std::vector<gl::PreparedTexture>> textures = std::async(std::launch::async, [&] {
    std::vector<gl::PreparedTexture> out;
    for (const Texture& t : scene.textures) out.push_back(gl::PrepareTexture(t, grey));
    return out;
  });
  // One vertex buffer; triangles grouped by (material, cell of kCellM x kCellM metres) so that
  // every sub-frame draws one glMultiDrawElements per material over the visible cells only.
  std::vector<float>& vertices = d.vertices;
  struct Tri {
    int material;
    int64_t cell;
    std::array<uint32_t, 3> v;
    bool cull;  // on a closed surface: back faces may be culled
    int lod_group, lod_level, lod_count;
  };
  std::vector<Tri> tris;
  std::vector<uint32_t> vertex_tags;  // LOD level + 1 (0: no LOD), for the closed-surface welding
  for (const Mesh& m : scene.meshes) {
    const int material = std::clamp(m.material, 0, static_cast<int>(d.materials.size()) - 1);
    const uint32_t base = static_cast<uint32_t>(vertices.size() / 8);
    for (size_t v = 0; v < m.positions.size(); ++v) {
      const Eigen::Vector3f n = v < m.normals.size() ? m.normals[v] : Eigen::Vector3f(0, 0, 1);
      const Eigen::Vector2f t = v < m.uvs.size() ? m.uvs[v] : Eigen::Vector2f(0, 0);
      vertices.insert(vertices.end(), {m.positions[v].x(), m.positions[v].y(), m.positions[v].z(),
                                       n.x(), n.y(), n.z(), t.x(), t.y()});
      vertex_tags.push_back(m.lod_group < 0 ? 0u : static_cast<uint32_t>(m.lod_level) + 1u);
    }
    for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
      const Eigen::Vector3f c = (m.positions[m.indices[i]] + m.positions[m.indices[i + 1]] +
                                 m.positions[m.indices[i + 2]]) /
                                3.f;
      const int64_t cx = static_cast<int64_t>(std::floor(c.x() / kCellM));
      const int64_t cy = static_cast<int64_t>(std::floor(c.y() / kCellM));
      tris.push_back({material,
                      (cx + (1 << 20)) * (1 << 21) + (cy + (1 << 20)),
                      {base + m.indices[i], base + m.indices[i + 1], base + m.indices[i + 2]},
                      false,
                      m.lod_group,
                      m.lod_level,
                      m.lod_count});
    }
  }
  timespec c0{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  {
    std::vector<std::array<uint32_t, 3>> corners(tris.size());
    for (size_t i = 0; i < tris.size(); ++i) corners[i] = tris[i].v;
    const std::vector<uint8_t> closed = OrientClosedSurfaces(vertices, 8, &corners, &vertex_tags);
    for (size_t i = 0; i < tris.size(); ++i) {
      tris[i].v = corners[i];
      tris[i].cull = closed[i] && !d.materials[tris[i].material].alpha_test;
    }
  }
  timespec c1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  spdlog::debug("render: closed surfaces of {} triangles in {:.1f} ms CPU", tris.size(),
                1e3 * double(c1.tv_sec - c0.tv_sec) + 1e-6 * double(c1.tv_nsec - c0.tv_nsec));
  // Material order: by draw_order, then index, so that the ground is drawn after what hides it.
  std::vector<int> rank(d.materials.size());
  {
    std::vector<int> order(d.materials.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return d.materials[a].draw_order < d.materials[b].draw_order;
    });
    for (size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i);
  }
  std::stable_sort(tris.begin(), tris.end(), [&](const Tri& a, const Tri& b) {
    if (a.material != b.material) return rank[a.material] < rank[b.material];
    if (a.cull != b.cull) return a.cull;
    if (a.cell != b.cell) return a.cell < b.cell;
    return a.lod_group != b.lod_group ? a.lod_group < b.lod_group : a.lod_level < b.lod_level;
  });
  std::vector<uint32_t>& indices = d.indices;
  indices.reserve(tris.size() * 3);
  d.batches.clear();
  for (const Tri& t : tris) {
    if (d.batches.empty() || d.batches.back().material != t.material ||
        d.batches.back().cell != t.cell || d.batches.back().cull != t.cull ||
        d.batches.back().lod_group != t.lod_group || d.batches.back().lod_level != t.lod_level ||
        d.batches.back().lod_count != t.lod_count) {
      Batch b;
      b.material = t.material;
      b.rank = rank[t.material];
      b.cell = t.cell;
      b.cull = t.cull;
      b.lod_group = t.lod_group;
      b.lod_level = t.lod_level;
      b.lod_count = t.lod_count;
      b.first_index = static_cast<GLsizei>(indices.size());
      b.lo = Eigen::Vector3f::Constant(1e30f);
      b.hi = Eigen::Vector3f::Constant(-1e30f);
      d.batches.push_back(b);
    }
    Batch& b = d.batches.back();
    for (uint32_t v : t.v) {
      indices.push_back(v);
      const Eigen::Vector3f p(vertices[8 * v], vertices[8 * v + 1], vertices[8 * v + 2]);
      b.lo = b.lo.cwiseMin(p);
      b.hi = b.hi.cwiseMax(p);
    }
    b.count += 3;
  }
  d.triangle_count = static_cast<int>(
      std::count_if(tris.begin(), tris.end(), [](const Tri& t) { return t.lod_level == 0; }));
  int groups = 0;
  for (const Batch& b : d.batches) groups = std::max(groups, b.lod_group + 1);
  d.group_lo.assign(groups, Eigen::Vector3f::Constant(1e30f));
  d.group_hi.assign(groups, Eigen::Vector3f::Constant(-1e30f));
  for (const Batch& b : d.batches) {
    if (b.lod_group < 0 || b.lod_level != 0) continue;
    d.group_lo[b.lod_group] = d.group_lo[b.lod_group].cwiseMin(b.lo);
    d.group_hi[b.lod_group] = d.group_hi[b.lod_group].cwiseMax(b.hi);
  }
  d.lod_distance_m = scene.lod_distance_m;
  d.textures = textures.get();
  return prepared;
}

int GlRenderer::TriangleCount(const PreparedScene& prepared) { return prepared.triangle_count; }

void GlRenderer::Upload(const SceneGeometry& scene) { Upload(*Prepare(scene, impl_->grey)); }

void GlRenderer::Upload(const PreparedScene& p) {
  Impl& d = *impl_;
  d.context.MakeCurrent();
  d.materials = p.materials;
  for (const gl::PreparedTexture& t : p.textures) d.textures.push_back(gl::UploadTexture(t));
  d.batches = p.batches;
  d.group_lo = p.group_lo;
  d.group_hi = p.group_hi;
  d.group_level.assign(p.group_lo.size(), 0);
  d.lod_distance_m = p.lod_distance_m;
  triangle_count_ = p.triangle_count;
  const std::vector<float>& vertices = p.vertices;
  const std::vector<uint32_t>& indices = p.indices;
  if (d.vao == 0) {
    glGenVertexArrays(1, &d.vao);
    glGenBuffers(1, &d.vbo);
    glGenBuffers(1, &d.ibo);
  }
  glBindVertexArray(d.vao);
  glBindBuffer(GL_ARRAY_BUFFER, d.vbo);
  glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(float), vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(uint32_t), indices.data(),
               GL_STATIC_DRAW);
  const GLsizei stride = 8 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(6 * sizeof(float)));
  glBindVertexArray(0);
  spdlog::debug("render: uploaded {} triangles in {} batches, {} textures", triangle_count_,
                d.batches.size(), d.textures.size());
}

}  // namespace abslam::sim
