// Road surface and meshes. Rows (stations along s) are adaptive: 2.5 cm or finer across bumps,
// lambda/6 where there is roughness, 0.5 m elsewhere; columns follow the roughness wavelength.
#include "sim/road/road.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRoughnessWaves = 24;
constexpr double kChunkLength = 25.0;

std::vector<Eigen::Vector2d> ToWorld(const std::vector<Eigen::Vector2d>& route, bool closed) {
  Require(route.size() >= 2, "road.route: expected at least 2 waypoints [x, y]");
  const RoadPath raw(route, closed);
  const Eigen::Vector2d t = raw.Tangent(0.0);
  Eigen::Matrix2d world_from_route;
  world_from_route << t.x(), t.y(), -t.y(), t.x();  // rotates t onto +x
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : route) out.push_back(world_from_route * (p - route.front()));
  return out;
}

struct ProfilePoint {
  double offset;  // metres beyond the carriageway edge
  double z;
};

}  // namespace

void RoadOptions::Check() const {
  Require(width_m >= 1.0 && width_m <= 50.0, "road.width_m: expected a number in [1, 50]");
  Require(roughness_amplitude_m >= 0.0 && roughness_amplitude_m <= 30.0,
          "road.roughness.amplitude_m: expected a number >= 0 (after shake.scale)");
  Require(roughness_wavelength_m >= 0.2, "road.roughness.wavelength_m: expected >= 0.2 m");
  Require(surface_grain >= 0.0 && surface_grain <= 2.0,
          "road.surface_grain: expected a number in [0, 2]");
  Require(before_start_m >= 0.0 && after_end_m >= 0.0, "road ends: expected non-negative lengths");
}

RoadOptions RoadOptionsFromScenario(const Scenario& s) {
  RoadOptions o;
  o.width_m = s.road.width_m;
  o.roughness_amplitude_m = s.road.roughness_amplitude_m * s.shake.scale;
  o.roughness_wavelength_m = s.road.roughness_wavelength_m;
  o.bumps = s.road.bumps;
  o.surface_grain = s.road.surface_grain;
  for (auto& b : o.bumps) b.height_m *= s.shake.scale;
  o.seed = s.seed;
  o.before_start_m = std::max(30.0, 3.0 * s.speed_mps + 15.0);
  o.after_end_m = std::max(60.0, 4.0 * s.speed_mps + 40.0);
  if (s.road.closed) {
    o.closed = true;
    o.before_start_m = o.after_end_m = 0.0;
  }
  return o;
}

Road::Road(const std::vector<Eigen::Vector2d>& route, const RoadOptions& options)
    : options_(options), path_(ToWorld(route, options.closed), options.closed) {
  options_.Check();
  for (size_t i = 0; i < options_.bumps.size(); ++i) {
    const BumpSpec& b = options_.bumps[i];
    if (b.at_m - 0.5 * b.length_m < 0.0 || b.at_m + 0.5 * b.length_m > path_.length()) {
      std::ostringstream os;
      os << "road.bumps[" << i << "].at_m: expected a bump within the smoothed route, 0 <= at_m -+ "
         << "length_m/2 <= " << path_.length() << " m; got at_m " << b.at_m;
      throw InputError(os.str());
    }
  }
  if (options_.roughness_amplitude_m > 0.0) {
    std::mt19937_64 rng(options_.seed * 0x9E3779B97F4A7C15ull + 0x524F4144ull);  // "ROAD"
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const double a = options_.roughness_amplitude_m / std::sqrt(double(kRoughnessWaves));
    for (int k = 0; k < kRoughnessWaves; ++k) {
      // Wavelengths log-uniform in [lambda/2, 2 lambda], random direction and phase.
      const double lambda = options_.roughness_wavelength_m * std::pow(2.0, 2.0 * uni(rng) - 1.0);
      const double angle = 2.0 * kPi * uni(rng);
      const double phase = 2.0 * kPi * uni(rng);
      const double kk = 2.0 * kPi / lambda;
      double ks = kk * std::cos(angle);
      // Closed: a whole number of periods per lap, so the surface meets itself at the join.
      if (options_.closed)
        ks = std::round(ks * path_.length() / (2.0 * kPi)) * 2.0 * kPi / path_.length();
      waves_.push_back({ks, kk * std::sin(angle), phase, a});
    }
  }
  double max_dip = 0.0;
  for (const auto& w : waves_) max_dip += w.amplitude;
  ground_z_ = -0.15 - max_dip;
}

double Road::BumpHeight(double s) const {
  s = path_.Wrap(s);
  double h = 0.0;
  for (const auto& b : options_.bumps) {
    const double x = s - b.at_m;
    if (std::abs(x) < 0.5 * b.length_m)
      h += 0.5 * b.height_m * (1.0 + std::cos(2.0 * kPi * x / b.length_m));
  }
  return h;
}

double Road::RoughnessHeight(double s, double d) const {
  s = path_.Wrap(s);
  double h = 0.0;
  for (const auto& w : waves_) h += w.amplitude * std::cos(w.ks * s + w.kd * d + w.phase);
  return h;
}

Eigen::Vector3d Road::SurfacePoint(double s, double d) const {
  const Eigen::Vector2d p = path_.Position(s) + d * path_.LeftNormal(s);
  return {p.x(), p.y(), SurfaceHeight(s, d)};
}

std::vector<double> Road::RowStations() const {
  const double s0 = -options_.before_start_m, s1 = path_.length() + options_.after_end_m;
  std::vector<double> rows;
  const double coarse = 0.5;
  const bool rough = !waves_.empty();
  const double fine_rough = std::min(coarse, options_.roughness_wavelength_m / 6.0);
  // Roughness is resolved finely over the drivable part; the far ends stay coarse.
  const double rough_lo = -15.0, rough_hi = path_.length() + 15.0;
  double s = s0;
  while (s < s1) {
    rows.push_back(s);
    s += (rough && s >= rough_lo && s < rough_hi) ? fine_rough : coarse;
  }
  rows.push_back(s1);
  for (const auto& b : options_.bumps) {
    const double step = std::clamp(b.length_m / 24.0, 0.005, 0.025);
    for (double x = b.at_m - 0.5 * b.length_m - step; x <= b.at_m + 0.5 * b.length_m + step;
         x += step) {
      rows.push_back(x);
    }
    rows.push_back(b.at_m);
  }
  for (double c = std::ceil(s0 / kChunkLength) * kChunkLength; c < s1; c += kChunkLength)
    rows.push_back(c);
  std::sort(rows.begin(), rows.end());
  std::vector<double> unique;
  for (double r : rows) {
    if (unique.empty() || r - unique.back() > 1e-3) unique.push_back(r);
  }
  return unique;
}

std::vector<double> Road::CarriagewayColumns() const {
  const double w = options_.width_m;
  const double step =
      waves_.empty() ? w / 4.0 : std::min(w / 4.0, options_.roughness_wavelength_m / 6.0);
  const int n = std::max(2, int(std::ceil(w / step)));
  std::vector<double> d;
  for (int j = 0; j <= n; ++j) d.push_back(0.5 * w - w * j / n);  // left edge to right edge
  return d;
}

namespace {

// Appends a grid of rows x cols vertices (row-major) with triangles CCW seen from above, given
// that columns run from left to right when looking along +s.
void AppendGrid(Mesh* mesh, size_t base, size_t rows, size_t cols) {
  for (size_t i = 0; i + 1 < rows; ++i) {
    for (size_t j = 0; j + 1 < cols; ++j) {
      const uint32_t a = uint32_t(base + i * cols + j), b = a + 1;
      const uint32_t c = uint32_t(a + cols), d = c + 1;
      mesh->indices.insert(mesh->indices.end(), {a, b, d, a, d, c});
    }
  }
}

}  // namespace

void Road::BuildChunk(const std::vector<double>& rows, RoadGeometry* geometry) const {
  const std::vector<double> cols = CarriagewayColumns();
  const double w = options_.width_m;
  Mesh road, shoulder;
  road.material = kRoadSurface;
  shoulder.material = kShoulder;
  const double eps = 0.01;
  for (double s : rows) {
    const Eigen::Vector2d c = path_.Position(s), n = path_.LeftNormal(s), t = path_.Tangent(s);
    for (double d : cols) {
      const double h = SurfaceHeight(s, d);
      const double dh_ds = (SurfaceHeight(s + eps, d) - SurfaceHeight(s - eps, d)) / (2 * eps);
      const double dh_dd = (SurfaceHeight(s, d + eps) - SurfaceHeight(s, d - eps)) / (2 * eps);
      const Eigen::Vector2d p = c + d * n;
      road.positions.emplace_back(float(p.x()), float(p.y()), float(h));
      const Eigen::Vector2d g = dh_ds * t + dh_dd * n;
      road.normals.push_back(Eigen::Vector3f(float(-g.x()), float(-g.y()), 1.f).normalized());
      road.uvs.emplace_back(float((0.5 * w - d) / w), float(s));
    }
    // Kerb and sidewalk profiles, left side (outwards, +n) listed from far to near so that the
    // columns still run left to right, then the right side from near to far.
    const double kerb_l = std::max(options_.kerb_height_m, SurfaceHeight(s, 0.5 * w) + 0.04);
    const double kerb_r = std::max(options_.kerb_height_m, SurfaceHeight(s, -0.5 * w) + 0.04);
    const double sw = options_.sidewalk_width_m;
    const std::vector<ProfilePoint> left = {{sw + 0.55, ground_z_},
                                            {sw + 0.25, kerb_l},
                                            {0.25, kerb_l},
                                            {0.03, kerb_l},
                                            {0.0, SurfaceHeight(s, 0.5 * w)}};
    const std::vector<ProfilePoint> right = {{0.0, SurfaceHeight(s, -0.5 * w)},
                                             {0.03, kerb_r},
                                             {0.25, kerb_r},
                                             {sw + 0.25, kerb_r},
                                             {sw + 0.55, ground_z_}};
    for (int side = 0; side < 2; ++side) {
      const auto& prof = side == 0 ? left : right;
      const double sign = side == 0 ? 1.0 : -1.0;
      for (const auto& q : prof) {
        const double d = sign * (0.5 * w + q.offset);
        const Eigen::Vector2d p = c + d * n;
        shoulder.positions.emplace_back(float(p.x()), float(p.y()), float(q.z));
        shoulder.uvs.emplace_back(float(q.offset), float(s));
        shoulder.normals.emplace_back(0.f, 0.f, 1.f);  // replaced below from the faces
      }
    }
  }
  AppendGrid(&road, 0, rows.size(), cols.size());
  // Shoulder: two separate grids (left 5 columns, right 5 columns) interleaved per row.
  const size_t per_row = 10;
  for (size_t i = 0; i + 1 < rows.size(); ++i) {
    for (size_t side = 0; side < 2; ++side) {
      for (size_t j = 0; j + 1 < 5; ++j) {
        const uint32_t a = uint32_t(i * per_row + side * 5 + j), b = a + 1;
        const uint32_t c = uint32_t(a + per_row), d = c + 1;
        shoulder.indices.insert(shoulder.indices.end(), {a, b, d, a, d, c});
      }
    }
  }
  // Face-averaged normals for the shoulder (kerb faces are steep).
  std::vector<Eigen::Vector3f> acc(shoulder.positions.size(), Eigen::Vector3f::Zero());
  for (size_t k = 0; k < shoulder.indices.size(); k += 3) {
    const uint32_t i0 = shoulder.indices[k], i1 = shoulder.indices[k + 1],
                   i2 = shoulder.indices[k + 2];
    const Eigen::Vector3f fn = (shoulder.positions[i1] - shoulder.positions[i0])
                                   .cross(shoulder.positions[i2] - shoulder.positions[i0]);
    acc[i0] += fn;
    acc[i1] += fn;
    acc[i2] += fn;
  }
  for (size_t k = 0; k < acc.size(); ++k) {
    shoulder.normals[k] = acc[k].norm() > 0 ? acc[k].normalized() : Eigen::Vector3f(0, 0, 1);
  }
  geometry->meshes.push_back(std::move(road));
  geometry->meshes.push_back(std::move(shoulder));
}

Mesh Road::BuildGround() const {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (double s = -options_.before_start_m; s <= path_.length() + options_.after_end_m; s += 1.0) {
    const Eigen::Vector2d p = path_.Position(s);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double margin = 150.0, cell = 10.0;
  lo -= Eigen::Vector2d::Constant(margin);
  hi += Eigen::Vector2d::Constant(margin);
  const int nx = int(std::ceil((hi.x() - lo.x()) / cell)),
            ny = int(std::ceil((hi.y() - lo.y()) / cell));
  Mesh g;
  g.material = kGround;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = lo.x() + i * cell, y = lo.y() + j * cell;
      g.positions.emplace_back(float(x), float(y), float(ground_z_));
      g.normals.emplace_back(0.f, 0.f, 1.f);
      g.uvs.emplace_back(float(x), float(y));
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = uint32_t(j * (nx + 1) + i), b = a + 1, c = a + uint32_t(nx + 1), d = c + 1;
      g.indices.insert(g.indices.end(), {a, b, d, a, d, c});  // x right, y up: CCW from above
    }
  }
  return g;
}

RoadGeometry Road::BuildGeometry() const {
  RoadGeometry geometry;
  geometry.road_width_m = options_.width_m;
  geometry.lanes = options_.width_m >= 5.0 ? 2 : 1;
  geometry.surface_grain = options_.surface_grain;
  const std::vector<double> rows = RowStations();
  size_t begin = 0;
  while (begin + 1 < rows.size()) {
    const double chunk_end = (std::floor(rows[begin] / kChunkLength + 1e-9) + 1.0) * kChunkLength;
    size_t end = begin;
    while (end + 1 < rows.size() && rows[end + 1] <= chunk_end + 1e-6) ++end;
    if (end == begin) ++end;
    BuildChunk(std::vector<double>(rows.begin() + long(begin), rows.begin() + long(end) + 1),
               &geometry);
    begin = end;
  }
  geometry.meshes.push_back(BuildGround());
  for (double s = -options_.before_start_m; s <= path_.length() + options_.after_end_m + 1e-9;
       s += 1.0) {
    CenterlineSample c;
    c.s_m = s;
    c.position = SurfacePoint(s, 0.0);
    const Eigen::Vector2d t = path_.Tangent(s);
    c.tangent = Eigen::Vector3d(t.x(), t.y(), 0.0);
    geometry.centerline.push_back(c);
  }
  return geometry;
}

TriangleSoup Road::CollisionSoup(const RoadGeometry& g) {
  // Exactly the render vertices (float) widened to double: what the camera sees is what the
  // wheels hit, bit for bit.
  TriangleSoup soup;
  for (const Mesh& m : g.meshes) {
    const uint32_t base = uint32_t(soup.vertices.size());
    for (const auto& p : m.positions) soup.vertices.push_back(p.cast<double>());
    for (uint32_t i : m.indices) soup.indices.push_back(base + i);
  }
  return soup;
}

}  // namespace abslam::sim
