// Closed-surface detection for back-face culling: a cube is closed and comes out wound
// counter-clockwise from outside whatever its input winding and normals; open shapes are left
// alone.
#include "sim/render/closed_surfaces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace abslam::sim {
namespace {

using Tris = std::vector<std::array<uint32_t, 3>>;

// Unit cube at `offset`, one vertex per corner per face (like an OBJ with face normals);
// normals_in: normals point inwards. Faces alternate their winding.
void AddCube(const Eigen::Vector3f& offset, bool normals_in, std::vector<float>* v, Tris* t,
             int skip_face = -1) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      if (axis * 2 + side == skip_face) continue;
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = side ? 1.f : -1.f;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(v->size() / 8);
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p = Eigen::Vector3f::Constant(0.5f) + 0.5f * n;
        p[a1] = (k == 1 || k == 2) ? 1.f : 0.f;
        p[a2] = (k >= 2) ? 1.f : 0.f;
        p += offset;
        const Eigen::Vector3f nn = normals_in ? -n : n;
        v->insert(v->end(), {p.x(), p.y(), p.z(), nn.x(), nn.y(), nn.z(), 0.f, 0.f});
      }
      if ((axis + side) % 2) {
        t->push_back({base, base + 1, base + 2});
        t->push_back({base, base + 2, base + 3});
      } else {
        t->push_back({base, base + 2, base + 1});
        t->push_back({base, base + 3, base + 2});
      }
    }
  }
}

Eigen::Vector3f P(const std::vector<float>& v, uint32_t i) {
  return Eigen::Vector3f(v[8 * i], v[8 * i + 1], v[8 * i + 2]);
}

// Every triangle's winding normal points away from the cube centre.
void ExpectOutward(const std::vector<float>& v, const Tris& t, size_t first, size_t count,
                   const Eigen::Vector3f& centre) {
  for (size_t i = first; i < first + count; ++i) {
    const Eigen::Vector3f a = P(v, t[i][0]), b = P(v, t[i][1]), c = P(v, t[i][2]);
    const Eigen::Vector3f g = (b - a).cross(c - a);
    EXPECT_GT(g.dot((a + b + c) / 3.f - centre), 0.f) << "triangle " << i;
  }
}

TEST(ClosedSurfaces, CubesAreClosedAndWoundOutwards) {
  for (bool normals_in : {false, true}) {
    std::vector<float> v;
    Tris t;
    AddCube({0, 0, 0}, normals_in, &v, &t);
    AddCube({3, 0, 0}, normals_in, &v, &t, /*skip_face=*/4);  // open box
    const Tris input = t;
    const std::vector<uint8_t> closed = OrientClosedSurfaces(v, 8, &t);
    ASSERT_EQ(closed.size(), t.size());
    for (size_t i = 0; i < 12; ++i) EXPECT_EQ(closed[i], 1) << i;
    for (size_t i = 12; i < t.size(); ++i) {
      EXPECT_EQ(closed[i], 0) << i;
      EXPECT_EQ(t[i], input[i]) << "open triangles keep their winding";
    }
    ExpectOutward(v, t, 0, 12, Eigen::Vector3f::Constant(0.5f));
  }
}

TEST(ClosedSurfaces, SingleQuadIsOpen) {
  std::vector<float> v = {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0,
                          1, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0};
  Tris t = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<uint8_t> closed = OrientClosedSurfaces(v, 8, &t);
  EXPECT_EQ(closed, std::vector<uint8_t>({0, 0}));
}

}  // namespace
}  // namespace abslam::sim
