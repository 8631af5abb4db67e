#include "tools/make_scenes/mesh_writer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>

#include "slam/util/atomic_file.h"

namespace abslam::make_scenes {

int MeshWriter::AddMaterial(const ObjMaterial& m) {
  materials_.push_back(m);
  return static_cast<int>(materials_.size()) - 1;
}

int MeshWriter::Vertex(const Eigen::Vector3f& p) {
  v_.push_back(p);
  return static_cast<int>(v_.size());
}
int MeshWriter::Uv(const Eigen::Vector2f& t) {
  t_.push_back(t);
  return static_cast<int>(t_.size());
}
int MeshWriter::Normal(const Eigen::Vector3f& n) {
  n_.push_back(n.normalized());
  return static_cast<int>(n_.size());
}

void MeshWriter::Triangle(int material, const Eigen::Vector3f* p, const Eigen::Vector2f* t,
                          const Eigen::Vector3f* n) {
  Face f;
  f.material = material;
  for (int k = 0; k < 3; ++k) {
    f.v[k] = Vertex(p[k]);
    f.t[k] = Uv(t[k]);
    f.n[k] = Normal(n[k]);
  }
  faces_.push_back(f);
}

void MeshWriter::Quad(int material, const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
                      const Eigen::Vector3f& p2, const Eigen::Vector3f& p3, Eigen::Vector2f uv0,
                      Eigen::Vector2f uv1, Eigen::Vector2f uv2, Eigen::Vector2f uv3) {
  const Eigen::Vector3f n = (p1 - p0).cross(p2 - p0).normalized();
  const Eigen::Vector3f a[3] = {p0, p1, p2}, b[3] = {p0, p2, p3};
  const Eigen::Vector2f ta[3] = {uv0, uv1, uv2}, tb[3] = {uv0, uv2, uv3};
  const Eigen::Vector3f nn[3] = {n, n, n};
  Triangle(material, a, ta, nn);
  Triangle(material, b, tb, nn);
}

void MeshWriter::Box(int material, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                     float tile_m, bool bottom) {
  const Eigen::Vector3f d = hi - lo;
  auto uv = [&](float w, float h) {
    return tile_m > 0 ? Eigen::Vector2f(w / tile_m, h / tile_m) : Eigen::Vector2f(1, 1);
  };
  const float x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
  // front (+y), back (-y), right (+x), left (-x), top, bottom
  Eigen::Vector2f s = uv(d.x(), d.z());
  Quad(material, {x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}, {0, 0}, {s.x(), 0}, s,
       {0, s.y()});
  Quad(material, {x1, y0, z0}, {x0, y0, z0}, {x0, y0, z1}, {x1, y0, z1}, {0, 0}, {s.x(), 0}, s,
       {0, s.y()});
  s = uv(d.y(), d.z());
  Quad(material, {x1, y1, z0}, {x1, y0, z0}, {x1, y0, z1}, {x1, y1, z1}, {0, 0}, {s.x(), 0}, s,
       {0, s.y()});
  Quad(material, {x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}, {0, 0}, {s.x(), 0}, s,
       {0, s.y()});
  s = uv(d.x(), d.y());
  Quad(material, {x0, y0, z1}, {x0, y1, z1}, {x1, y1, z1}, {x1, y0, z1}, {0, 0}, {0, s.y()}, s,
       {s.x(), 0});
  if (bottom) {
    Quad(material, {x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}, {0, 0}, {s.x(), 0}, s,
         {0, s.y()});
  }
}

void MeshWriter::Cylinder(int material, const Eigen::Vector3f& base, char axis, float radius,
                          float length, int sides, float tile_m) {
  Eigen::Matrix3f r = Eigen::Matrix3f::Identity();  // local z -> axis
  if (axis == 'x')
    r = Eigen::AngleAxisf(float(M_PI / 2), Eigen::Vector3f::UnitY()).toRotationMatrix();
  if (axis == 'y')
    r = Eigen::AngleAxisf(float(-M_PI / 2), Eigen::Vector3f::UnitX()).toRotationMatrix();
  const float circumference = float(2 * M_PI) * radius;
  for (int i = 0; i < sides; ++i) {
    const float a0 = float(2 * M_PI) * i / sides, a1 = float(2 * M_PI) * (i + 1) / sides;
    const Eigen::Vector3f n0(std::cos(a0), std::sin(a0), 0), n1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f p[4] = {base + r * (radius * n0), base + r * (radius * n1),
                                  base + r * (radius * n1 + Eigen::Vector3f(0, 0, length)),
                                  base + r * (radius * n0 + Eigen::Vector3f(0, 0, length))};
    const float u0 = circumference * i / sides / tile_m,
                u1 = circumference * (i + 1) / sides / tile_m;
    const float v1 = length / tile_m;
    const Eigen::Vector3f na[3] = {r * n0, r * n1, r * n1}, nb[3] = {r * n0, r * n1, r * n0};
    const Eigen::Vector3f ta[3] = {p[0], p[1], p[2]}, tb[3] = {p[0], p[2], p[3]};
    const Eigen::Vector2f ua[3] = {{u0, 0}, {u1, 0}, {u1, v1}},
                          ub[3] = {{u0, 0}, {u1, v1}, {u0, v1}};
    Triangle(material, ta, ua, na);
    Triangle(material, tb, ub, nb);
  }
}

void MeshWriter::Disc(int material, const Eigen::Vector3f& centre, char axis, float radius,
                      int sides) {
  const Eigen::Vector3f n = axis == 'x' ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  const Eigen::Vector3f a = axis == 'x' ? Eigen::Vector3f::UnitY() : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f b = Eigen::Vector3f::UnitZ();
  for (int i = 0; i < sides; ++i) {
    const float a0 = float(2 * M_PI) * i / sides, a1 = float(2 * M_PI) * (i + 1) / sides;
    const Eigen::Vector3f p[3] = {centre, centre + radius * (std::cos(a0) * a + std::sin(a0) * b),
                                  centre + radius * (std::cos(a1) * a + std::sin(a1) * b)};
    const Eigen::Vector2f t[3] = {{0.5f, 0.5f},
                                  {0.5f + 0.5f * std::cos(a0), 0.5f + 0.5f * std::sin(a0)},
                                  {0.5f + 0.5f * std::cos(a1), 0.5f + 0.5f * std::sin(a1)}};
    const Eigen::Vector3f nn[3] = {n, n, n};
    Triangle(material, p, t, nn);
  }
}

void MeshWriter::Blob(int material, const Eigen::Vector3f& centre, const Eigen::Vector3f& radii,
                      float jitter, unsigned seed, int subdivisions) {
  // Icosahedron, one subdivision.
  const float t = (1.f + std::sqrt(5.f)) / 2.f;
  std::vector<Eigen::Vector3f> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    v.push_back((v[a] + v[b]).normalized());
    return mid[key] = static_cast<int>(v.size()) - 1;
  };
  std::vector<std::array<int, 3>> g;
  for (const auto& tri : f) {
    if (subdivisions < 1) {
      g.push_back(tri);
      continue;
    }
    const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
              c = midpoint(tri[2], tri[0]);
    g.push_back({tri[0], a, c});
    g.push_back({tri[1], b, a});
    g.push_back({tri[2], c, b});
    g.push_back({a, b, c});
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(1.f - jitter, 1.f + jitter);
  std::vector<float> scale(v.size());
  for (auto& s : scale) s = uni(rng);
  for (const auto& tri : g) {
    Eigen::Vector3f p[3], n[3];
    Eigen::Vector2f uv[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& d = v[tri[k]];
      p[k] = centre + (d * scale[tri[k]]).cwiseProduct(radii);
      n[k] = d.cwiseQuotient(radii).normalized();
      uv[k] = {2.f * (std::atan2(d.y(), d.x()) / float(2 * M_PI) + 0.5f),
               1.5f * (d.z() * 0.5f + 0.5f)};
    }
    // Seam: keep the three u values on one side.
    if (std::max({uv[0].x(), uv[1].x(), uv[2].x()}) - std::min({uv[0].x(), uv[1].x(), uv[2].x()}) >
        1.f) {
      for (auto& u : uv) {
        if (u.x() < 1.f) u.x() += 2.f;
      }
    }
    Triangle(material, p, uv, n);
  }
}

void MeshWriter::Write(const std::filesystem::path& dir, const std::string& name) const {
  std::ostringstream mtl;
  mtl << "# written by tools/make_scenes\n";
  for (const ObjMaterial& m : materials_) {
    mtl << "newmtl " << m.name << "\n";
    mtl << "Kd " << m.kd.x() << " " << m.kd.y() << " " << m.kd.z() << "\n";
    if (m.ke.squaredNorm() > 0)
      mtl << "Ke " << m.ke.x() << " " << m.ke.y() << " " << m.ke.z() << "\n";
    if (!m.texture.empty()) mtl << "map_Kd " << m.texture << "\n";
  }
  std::ostringstream obj;
  obj << "# written by tools/make_scenes: z up, +y faces the road\nmtllib " << name << ".mtl\n";
  char buf[160];
  for (const auto& p : v_) {
    std::snprintf(buf, sizeof(buf), "v %.4f %.4f %.4f\n", p.x(), p.y(), p.z());
    obj << buf;
  }
  for (const auto& t : t_) {
    std::snprintf(buf, sizeof(buf), "vt %.4f %.4f\n", t.x(), t.y());
    obj << buf;
  }
  for (const auto& n : n_) {
    std::snprintf(buf, sizeof(buf), "vn %.3f %.3f %.3f\n", n.x(), n.y(), n.z());
    obj << buf;
  }
  int current = -1;
  for (const Face& f : faces_) {
    if (f.material != current) {
      obj << "usemtl " << materials_[f.material].name << "\n";
      current = f.material;
    }
    obj << "f";
    for (int k = 0; k < 3; ++k) obj << " " << f.v[k] << "/" << f.t[k] << "/" << f.n[k];
    obj << "\n";
  }
  WriteFileAtomic(dir / (name + ".mtl"), mtl.str());
  WriteFileAtomic(dir / (name + ".obj"), obj.str());
}

}  // namespace abslam::make_scenes
