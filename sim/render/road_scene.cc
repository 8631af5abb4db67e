#include "sim/render/road_scene.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "sim/render/procedural.h"
#include "sim/render/road_lod.h"
#include "slam/util/error.h"

namespace abslam::sim {

SceneGeometry RoadScene(const RoadGeometry& road, uint64_t seed) {
  SceneGeometry g;
  g.textures.push_back(
      TextureFromBgr(MakeRoadSurface(std::max(1, road.lanes), road.road_width_m,
                                     kRoadTextureLengthM, seed, road.surface_grain),
                     "procedural:road"));
  g.textures.push_back(TextureFromBgr(MakeShoulder(seed), "procedural:shoulder"));
  g.textures.push_back(TextureFromBgr(MakeGround(seed), "procedural:ground"));
  g.materials.resize(kNumRoadMaterials);
  Material& surface = g.materials[kRoadSurface];
  surface.texture = 0;
  surface.uv_scale = {1.f, static_cast<float>(1.0 / kRoadTextureLengthM)};
  surface.snow_cover = 0.55f;  // driven-on: partly cleared
  surface.specular = 0.02f;
  surface.draw_order = 1;
  Material& shoulder = g.materials[kShoulder];
  shoulder.texture = 1;
  shoulder.uv_scale = Eigen::Vector2f::Constant(static_cast<float>(1.0 / kShoulderTileM));
  shoulder.snow_cover = 0.9f;
  shoulder.draw_order = 1;
  Material& ground = g.materials[kGround];
  ground.texture = 2;
  ground.uv_scale = Eigen::Vector2f::Constant(static_cast<float>(1.0 / kGroundTileM));
  ground.wet_response = 0.5f;
  ground.draw_order = 2;
  for (const Mesh& m : road.meshes) {
    Require(m.material >= 0 && m.material < kNumRoadMaterials,
            "road mesh: material must be a RoadMaterial, got " + std::to_string(m.material));
    g.meshes.push_back(m);
  }
  // Distant chunks of carriageway and shoulder with rows at least 2 m, then 6 m apart: at
  // 20 m a 0.5 m row is under a pixel tall (camera 1.6 m up), and the slivers cost llvmpipe
  // per triangle. Beyond 20 m 2 m rows are ~2.5 px and beyond 60 m 6 m rows ~0.9 px.
  // Their columns too: the carriageway's 0.5 m columns (for the roughness) as 1 m, then 1.75 m
  // ones; the sidewalk loses its middle column (flat there, uv linear). Texture coordinates
  // are linear across, so only the mm roughness between columns is lost, at 3-8 px per column.
  AddRoadLevels({kRoadSurface, kShoulder}, {2.0, 6.0}, {20.f, 60.f}, &g,
                {{kRoadSurface, {7, 4}}, {kShoulder, {3, 3}}});
  // Near shoulders too lose the middle column of the flat sidewalk top (the same surface).
  for (Mesh& m : g.meshes) {
    if (m.material != kShoulder || m.lod_level != 0) continue;
    Mesh thinned = ThinGrid(m, 0.0, 3);
    if (!thinned.indices.empty()) m.indices = std::move(thinned.indices);
  }
  // Ground strips 6 m wide along the shoulders' outer edges; the ground grid's cells that lie
  // wholly under road, shoulders and strips are then left out (they were rasterised over ~0.45
  // of every image and hidden). The rest of the ground in 10 m cells in 80 m chunks, one fan
  // each beyond 60 m (most of the ground in view is that far, and hidden or seen at grazing
  // angles).
  constexpr float kStripM = 6.f;
  AddGroundStrips(kShoulder, kGround, kStripM, &g);
  double edge_m = 1e30;  // smallest distance of a shoulder's outer edge from the centreline
  const auto nearest = [&road](const Eigen::Vector2d& p, size_t* index) {
    double best = 1e30;
    for (size_t i = 0; i < road.centerline.size(); ++i) {
      const double d2 = (road.centerline[i].position.head<2>() - p).squaredNorm();
      if (d2 < best) {
        best = d2;
        *index = i;
      }
    }
    return std::sqrt(best);
  };
  for (const Mesh& m : g.meshes) {
    if (m.material != kShoulder || m.lod_level != 0) continue;
    for (size_t v = 0; v + 9 < m.positions.size(); v += 10) {
      for (size_t c : {v, v + 9}) {
        size_t i = 0;
        edge_m = std::min(edge_m, nearest(m.positions[c].head<2>().cast<double>(), &i));
      }
    }
  }
  const double cover_m = edge_m + kStripM - 0.5;  // margin for chords on curves
  const size_t samples = road.centerline.size();
  const auto covered = [&](const Eigen::Vector2f& lo, const Eigen::Vector2f& hi) {
    if (samples < 8 || edge_m > 1e29) return false;
    for (int k = 0; k < 9; ++k) {  // corners, edge midpoints, centre (centre first)
      const int kx = (k + 4) % 9 % 3, ky = (k + 4) % 9 / 3;
      const Eigen::Vector2d p(lo.x() + 0.5 * kx * double(hi.x() - lo.x()),
                              lo.y() + 0.5 * ky * double(hi.y() - lo.y()));
      size_t i = 0;
      // Near the ends of the road the strips stop: only the interior counts as covered.
      if (nearest(p, &i) > cover_m || i < 2 || i + 3 > samples) {
        return false;
      }
    }
    return true;
  };
  SplitGround(kGround, 8, 2, &g, covered);
  return g;
}

}  // namespace abslam::sim
