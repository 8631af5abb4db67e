// Road: the bump profile against the analytic cosine (function and mesh), curvature continuity
// at the waypoints, the world frame convention, roughness statistics and determinism.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "sim/road/road.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Height of the triangle soup at (x, y): the first triangle (seen from above) containing it.
std::optional<double> MeshHeight(const TriangleSoup& soup, double x, double y, double min_z) {
  for (size_t k = 0; k < soup.indices.size(); k += 3) {
    const Eigen::Vector3d &a = soup.vertices[soup.indices[k]],
                          &b = soup.vertices[soup.indices[k + 1]],
                          &c = soup.vertices[soup.indices[k + 2]];
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-12) continue;
    const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
    const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
    if (l1 < -1e-9 || l2 < -1e-9 || l1 + l2 > 1 + 1e-9) continue;
    const double z = a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z());
    if (z > min_z) return z;  // skip the ground plane below the road
  }
  return std::nullopt;
}

TEST(Road, BumpMatchesAnalyticProfile) {
  RoadOptions o;
  o.bumps = {BumpSpec{40.0, 0.10, 0.5}};
  const Road road({{0, 0}, {100, 0}}, o);
  const TriangleSoup soup = road.BuildCollision();
  double max_err_fn = 0, max_err_mesh = 0;
  for (double s = 39.6; s <= 40.4; s += 0.01) {
    const double x = s - 40.0;
    const double analytic = std::abs(x) < 0.25 ? 0.05 * (1 + std::cos(2 * kPi * x / 0.5)) : 0.0;
    max_err_fn = std::max(max_err_fn, std::abs(road.SurfaceHeight(s, 1.3) - analytic));
    const auto z = MeshHeight(soup, s, 1.3, -0.01);
    ASSERT_TRUE(z.has_value()) << s;
    max_err_mesh = std::max(max_err_mesh, std::abs(*z - analytic));
  }
  EXPECT_LT(max_err_fn, 1e-12);
  EXPECT_LT(max_err_mesh, 1.5e-3);  // 2.1 cm rows: chord error of the cosine
  EXPECT_NEAR(road.SurfaceHeight(40.0, -3.4), 0.10, 1e-12);  // across the whole width
  EXPECT_NEAR(*MeshHeight(soup, 40.0, -3.4, -0.01), 0.10, 1e-6);
  EXPECT_NEAR(road.SurfaceHeight(39.75, 0.0), 0.0, 1e-12);
}

TEST(Road, PathIsC2ThroughWaypoints) {
  const RoadPath path({{0, 0}, {50, 0}, {62, 3}, {68, 12}, {70, 25}, {70, 60}});
  // Curvature sampled every 5 cm never jumps: continuity, also at the waypoints.
  double max_jump = 0.0, prev = path.Curvature(0.0);
  for (double s = 0.05; s < path.length(); s += 0.05) {
    const double k = path.Curvature(s);
    max_jump = std::max(max_jump, std::abs(k - prev));
    prev = k;
  }
  EXPECT_LT(max_jump, 2e-3);
  // Passes through the waypoints and is arc-length parameterised.
  double s_hint = 0.0, d_min = 1e9;
  for (double s = 0; s < path.length(); s += 0.01)
    d_min = std::min(d_min, (path.Position(s) - Eigen::Vector2d(62, 3)).norm());
  EXPECT_LT(d_min, 0.01);
  const double ds = 0.01;
  EXPECT_NEAR((path.Position(30.0 + ds) - path.Position(30.0)).norm(), ds, 1e-6);
  EXPECT_NEAR((path.Position(80.0 + ds) - path.Position(80.0)).norm(), ds, 1e-6);
  // Projection finds the arc length back.
  const Eigen::Vector2d p = path.Position(77.7) + 0.8 * path.LeftNormal(77.7);
  EXPECT_NEAR(path.Project(p, 75.0), 77.7, 1e-4);
  (void)s_hint;
}

TEST(Road, WorldFrameStartsAtOriginAlongX) {
  RoadOptions o;
  const Road road({{10, 5}, {10, 105}}, o);  // heading +y in scenario coordinates
  EXPECT_NEAR(road.path().Position(0).norm(), 0.0, 1e-9);
  EXPECT_NEAR(road.path().Tangent(0).x(), 1.0, 1e-9);
  EXPECT_NEAR(road.length(), 100.0, 1e-6);
}

TEST(Road, BumpPastTheEndIsRejected) {
  RoadOptions o;
  o.bumps = {BumpSpec{99.9, 0.1, 0.5}};
  try {
    Road road({{0, 0}, {100, 0}}, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("road.bumps[0].at_m"), std::string::npos) << e.what();
  }
}

TEST(Road, RoughnessIsSeededAndHasTheAmplitude) {
  RoadOptions o;
  o.roughness_amplitude_m = 0.02;
  o.roughness_wavelength_m = 1.0;
  o.seed = 3;
  const Road a({{0, 0}, {200, 0}}, o), b({{0, 0}, {200, 0}}, o);
  o.seed = 4;
  const Road c({{0, 0}, {200, 0}}, o);
  double sum2 = 0;
  int n = 0;
  bool differs = false;
  for (double s = 0; s < 200; s += 0.07) {
    for (double d = -3; d <= 3; d += 0.5) {
      const double h = a.RoughnessHeight(s, d);
      EXPECT_EQ(h, b.RoughnessHeight(s, d));
      differs |= std::abs(h - c.RoughnessHeight(s, d)) > 1e-4;
      sum2 += h * h;
      ++n;
    }
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(std::sqrt(sum2 / n) * std::sqrt(2.0), 0.02, 0.004);  // amplitude = RMS * sqrt 2
}

TEST(Road, GeometryUsesMaterialSlotsAndCentreline) {
  RoadOptions o;
  o.bumps = {BumpSpec{20.0, 0.08, 0.5}};
  const Road road({{0, 0}, {60, 0}, {90, 20}}, o);
  const RoadGeometry g = road.BuildGeometry();
  int counts[kNumRoadMaterials] = {0, 0, 0};
  for (const Mesh& m : g.meshes) {
    ASSERT_GE(m.material, 0);
    ASSERT_LT(m.material, kNumRoadMaterials);
    ++counts[m.material];
    ASSERT_EQ(m.positions.size(), m.normals.size());
    ASSERT_EQ(m.positions.size(), m.uvs.size());
    for (uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
    if (m.material == kRoadSurface) {
      for (const auto& uv : m.uvs) {
        ASSERT_GE(uv.x(), -1e-6f);
        ASSERT_LE(uv.x(), 1.0f + 1e-6f);
      }
      // Triangles face up (counter-clockwise seen from above).
      for (size_t k = 0; k < m.indices.size(); k += 3) {
        const Eigen::Vector3f n =
            (m.positions[m.indices[k + 1]] - m.positions[m.indices[k]])
                .cross(m.positions[m.indices[k + 2]] - m.positions[m.indices[k]]);
        ASSERT_GT(n.z(), 0.f);
      }
    }
  }
  EXPECT_GT(counts[kRoadSurface], 1);
  EXPECT_GT(counts[kShoulder], 1);
  EXPECT_EQ(counts[kGround], 1);
  ASSERT_GT(g.centerline.size(), 100u);
  for (size_t i = 1; i < g.centerline.size(); ++i) {
    EXPECT_LE((g.centerline[i].position - g.centerline[i - 1].position).head<2>().norm(),
              1.0 + 1e-6);
  }
}

// A closed route: the periodic spline meets its start with position, heading and curvature
// continuous, s wraps over laps, bumps repeat every lap and the surface meets itself.
TEST(Road, ClosedPathJoinsC2AndWraps) {
  const std::vector<Eigen::Vector2d> route{{0, 0},     {120, 0}, {140, 20}, {140, 90},
                                           {120, 110}, {0, 110}, {-20, 90}, {-20, 20}};
  const RoadPath path(route, true);
  const double l = path.length();
  EXPECT_GT(l, 493.0);  // the polygon's perimeter
  EXPECT_LT(l, 530.0);
  EXPECT_LT((path.Position(l) - path.Position(0.0)).norm(), 1e-9);
  EXPECT_LT((path.Position(l - 1e-4) - path.Position(0.0)).norm(), 2e-4);
  EXPECT_LT((path.Tangent(l - 1e-4) - path.Tangent(1e-4)).norm(), 1e-4);
  double max_jump = 0.0, prev = path.Curvature(-5.0);
  for (double s = -4.95; s < l + 5.0; s += 0.05) {
    const double k = path.Curvature(s);
    max_jump = std::max(max_jump, std::abs(k - prev));
    prev = k;
  }
  EXPECT_LT(max_jump, 2e-3);
  EXPECT_LT((path.Position(37.5 + 2 * l) - path.Position(37.5)).norm(), 1e-9);
  const Eigen::Vector2d p = path.Position(l + 3.0) + 0.5 * path.LeftNormal(3.0);
  EXPECT_NEAR(path.Project(p, l + 1.0), l + 3.0, 1e-4);

  RoadOptions o;
  o.closed = true;
  o.before_start_m = o.after_end_m = 0.0;
  o.roughness_amplitude_m = 0.01;
  o.bumps = {BumpSpec{50.0, 0.1, 0.5}};
  const Road road(route, o);
  EXPECT_NEAR(road.BumpHeight(50.0 + road.length()), 0.1, 1e-9);
  EXPECT_NEAR(road.SurfaceHeight(road.length() - 1e-6, 1.0), road.SurfaceHeight(0.0, 1.0), 1e-6);
  EXPECT_THROW(RoadPath({{0, 0}, {10, 0}}, true), InputError);
}

}  // namespace
}  // namespace abslam::sim
