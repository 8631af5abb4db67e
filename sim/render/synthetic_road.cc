#include "sim/render/synthetic_road.h"

#include <cmath>

namespace abslam::sim {
namespace {

// Adds a strip between two offset curves (lateral offsets a < b, heights za, zb) to mesh.
void AddStrip(const std::vector<CenterlineSample>& c, double a, double b, double za, double zb,
              bool uv_across_unit, double width_m, Mesh& mesh) {
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  for (const CenterlineSample& s : c) {
    const Eigen::Vector3d left(-s.tangent.y(), s.tangent.x(), 0.0);
    for (int k = 0; k < 2; ++k) {
      const double off = k == 0 ? a : b;
      const double z = k == 0 ? za : zb;
      const Eigen::Vector3d p = s.position + left * off + Eigen::Vector3d(0, 0, z);
      mesh.positions.emplace_back(p.cast<float>());
      Eigen::Vector3d n(0, 0, 1);
      if (std::abs(zb - za) > 1e-9) {
        // Sloped (kerb face): normal across.
        const Eigen::Vector3d across = left * (b - a) + Eigen::Vector3d(0, 0, zb - za);
        n = (s.tangent.cross(across)).normalized();
        if (n.z() < 0) n = -n;
      }
      mesh.normals.emplace_back(n.cast<float>());
      // Carriageway: uv.x 0 at the left edge -> 1 at the right edge (left is +offset).
      const double u = uv_across_unit ? (width_m / 2 - off) / width_m : -off;
      mesh.uvs.emplace_back(static_cast<float>(u), static_cast<float>(s.s_m));
    }
  }
  for (uint32_t i = 0; i + 1 < c.size(); ++i) {
    const uint32_t v0 = base + 2 * i, v1 = v0 + 1, v2 = v0 + 2, v3 = v0 + 3;
    mesh.indices.insert(mesh.indices.end(), {v0, v2, v1, v1, v2, v3});
  }
}

}  // namespace

RoadGeometry MakeSyntheticRoad(const std::vector<Eigen::Vector2d>& route, double width_m, int lanes,
                               double shoulder_m, double ground_m) {
  RoadGeometry road;
  road.road_width_m = width_m;
  road.lanes = lanes;
  double s_total = 0.0;
  for (size_t i = 0; i + 1 < route.size(); ++i) {
    const Eigen::Vector2d& a = route[i];
    const Eigen::Vector2d& b = route[i + 1];
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len)));
    for (int k = 0; k < n || (i + 2 == route.size() && k == n); ++k) {
      const double t = double(k) / n;
      CenterlineSample s;
      s.s_m = s_total + t * len;
      const Eigen::Vector2d p = a + t * (b - a);
      s.position = Eigen::Vector3d(p.x(), p.y(), 0.0);
      const Eigen::Vector2d d = (b - a).normalized();
      s.tangent = Eigen::Vector3d(d.x(), d.y(), 0.0);
      road.centerline.push_back(s);
    }
    s_total += len;
  }
  const double hw = width_m / 2;
  const double kerb = 0.12;
  Mesh carriageway, shoulder, ground;
  carriageway.material = kRoadSurface;
  shoulder.material = kShoulder;
  ground.material = kGround;
  AddStrip(road.centerline, -hw, hw, 0, 0, true, width_m, carriageway);
  AddStrip(road.centerline, hw, hw + 0.02, 0, kerb, false, width_m, shoulder);
  AddStrip(road.centerline, -hw - 0.02, -hw, kerb, 0, false, width_m, shoulder);
  AddStrip(road.centerline, hw + 0.02, hw + shoulder_m, kerb, kerb, false, width_m, shoulder);
  AddStrip(road.centerline, -hw - shoulder_m, -hw - 0.02, kerb, kerb, false, width_m, shoulder);
  AddStrip(road.centerline, hw + shoulder_m, hw + ground_m, kerb, 0.0, false, width_m, ground);
  AddStrip(road.centerline, -hw - ground_m, -hw - shoulder_m, 0.0, kerb, false, width_m, ground);
  road.meshes = {carriageway, shoulder, ground};
  return road;
}

}  // namespace abslam::sim
