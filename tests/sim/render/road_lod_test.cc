// Row thinning of the road's strip meshes (road_lod.h): kept rows, shared boundary rows,
// triangle pattern and orientation, refusal of meshes that are not strips.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sim/render/road_lod.h"

namespace abslam::sim {
namespace {

// rows x cols vertices, row r at station s = 0.5 r (uv.y), quads split as sim/road does.
Mesh Strip(int rows, int cols) {
  Mesh m;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      m.positions.emplace_back(0.5f * r, float(c), 0.f);
      m.normals.emplace_back(0.f, 0.f, 1.f);
      m.uvs.emplace_back(float(c), 0.5f * r);
    }
  }
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const uint32_t a = r * cols + c, b = a + 1, cc = a + cols, d = cc + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, cc});
    }
  }
  return m;
}

TEST(RoadLod, KeepsEveryStepAndTheLastRow) {
  const Mesh fine = Strip(52, 4);  // stations 0 .. 25.5 m
  const Mesh coarse = ThinRows(fine, 2.0);
  // Kept rows at 0, 2, ..., 24 m and the last one (25.5 m): 13 strips of 3 quads.
  ASSERT_EQ(coarse.indices.size(), size_t(13 * 3 * 6));
  std::vector<int> rows_used(52, 0);
  for (uint32_t v : coarse.indices) rows_used[v / 4] = 1;
  for (int r = 0; r < 52; ++r) {
    EXPECT_EQ(rows_used[r], (r % 4 == 0 || r == 51) ? 1 : 0) << "row " << r;
  }
  // Same orientation: every triangle still faces +z.
  for (size_t i = 0; i < coarse.indices.size(); i += 3) {
    const Eigen::Vector3f& p0 = coarse.positions[coarse.indices[i]];
    const Eigen::Vector3f& p1 = coarse.positions[coarse.indices[i + 1]];
    const Eigen::Vector3f& p2 = coarse.positions[coarse.indices[i + 2]];
    EXPECT_LT((p1 - p0).cross(p2 - p0).z(), 0.f);  // as the fine strip's (clockwise from +z)
  }
}

TEST(RoadLod, GridKeepsBoundaryRowsWholeAndCoversTheStripOnce) {
  const Mesh fine = Strip(52, 15);  // 25.5 m x 14 m, 14 column segments
  const Mesh coarse = ThinGrid(fine, 2.0, 4);
  ASSERT_FALSE(coarse.indices.empty());
  // Every triangle keeps the orientation and together they cover the strip exactly once
  // (same orientation and the same total area inside the rectangle: no holes, no overlaps).
  double area = 0.0;
  for (size_t i = 0; i < coarse.indices.size(); i += 3) {
    const Eigen::Vector3f& p0 = coarse.positions[coarse.indices[i]];
    const Eigen::Vector3f& p1 = coarse.positions[coarse.indices[i + 1]];
    const Eigen::Vector3f& p2 = coarse.positions[coarse.indices[i + 2]];
    const float z = (p1 - p0).cross(p2 - p0).z();
    EXPECT_LT(z, 0.f);
    area += -0.5 * z;
  }
  EXPECT_NEAR(area, 25.5 * 14.0, 1e-3);
  // The first and last rows use every column (shared with neighbouring chunks), inner kept
  // rows only columns 0, 4, 7, 11, 14; rows between kept ones none.
  std::vector<std::vector<int>> used(52, std::vector<int>(15, 0));
  for (uint32_t v : coarse.indices) used[v / 15][v % 15] = 1;
  for (int c = 0; c < 15; ++c) {
    EXPECT_EQ(used[0][c], 1) << c;
    EXPECT_EQ(used[51][c], 1) << c;
    const bool coarse_col = c == 0 || c == 4 || c == 7 || c == 11 || c == 14;
    EXPECT_EQ(used[24][c], coarse_col ? 1 : 0) << c;
    EXPECT_EQ(used[2][c], 0) << c;
  }
  EXPECT_LT(coarse.indices.size(), ThinRows(fine, 2.0).indices.size() / 2);
  Mesh skip = Strip(6, 3);
  skip.indices.insert(skip.indices.end(), {0, 1, 6});
  EXPECT_TRUE(ThinGrid(skip, 2.0, 1).indices.empty());
}

// nx x ny flat cells of 10 m as sim/road's ground: rows of equal y, cells a b d, a d c.
Mesh Ground(int nx, int ny) {
  Mesh g;
  g.material = 2;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      g.positions.emplace_back(10.f * i - 35.f, 10.f * j + 5.f, -0.15f);
      g.normals.emplace_back(0.f, 0.f, 1.f);
      g.uvs.emplace_back(10.f * i - 35.f, 10.f * j + 5.f);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      g.indices.insert(g.indices.end(), {a, b, d, a, d, c});
    }
  }
  return g;
}

double UpArea(const Mesh& m) {  // sum of signed areas seen from above; every one must be > 0
  double area = 0.0;
  for (size_t i = 0; i < m.indices.size(); i += 3) {
    const Eigen::Vector3f& p0 = m.positions[m.indices[i]];
    const Eigen::Vector3f z =
        (m.positions[m.indices[i + 1]] - p0).cross(m.positions[m.indices[i + 2]] - p0);
    EXPECT_GT(z.z(), 0.f);
    area += 0.5 * z.z();
  }
  return area;
}

TEST(RoadLod, GroundChunksAreFansFarAwayWithTheFineBoundary) {
  SceneGeometry scene;
  scene.meshes = {Ground(20, 12)};
  ASSERT_TRUE(SplitGround(2, 8, 2, &scene));
  ASSERT_EQ(scene.meshes.size(), size_t(2 * 3 * 2));  // 3 x 2 chunks (8, 8, 4 by 8, 4)
  double fine_area = 0.0, coarse_area = 0.0;
  for (size_t k = 0; k < scene.meshes.size(); k += 2) {
    const Mesh& fine = scene.meshes[k];
    const Mesh& coarse = scene.meshes[k + 1];
    EXPECT_EQ(fine.lod_group, coarse.lod_group);
    EXPECT_EQ(fine.lod_level, 0);
    EXPECT_EQ(fine.lod_count, 2);
    EXPECT_EQ(coarse.lod_level, 2);
    const double a = UpArea(fine), c = UpArea(coarse);
    EXPECT_NEAR(c, a, 1e-2);
    fine_area += a;
    coarse_area += c;
    // Every fine boundary vertex is a coarse vertex (no T-junctions between levels).
    Eigen::Vector3f lo = fine.positions.front(), hi = fine.positions.back();
    size_t on_boundary = 0;
    for (const Eigen::Vector3f& p : fine.positions) {
      if (p.x() != lo.x() && p.x() != hi.x() && p.y() != lo.y() && p.y() != hi.y()) continue;
      ++on_boundary;
      EXPECT_NE(std::find(coarse.positions.begin(), coarse.positions.end(), p),
                coarse.positions.end());
    }
    EXPECT_EQ(coarse.positions.size(), on_boundary + 1);  // plus the centre
  }
  EXPECT_NEAR(fine_area, 200.0 * 120.0, 1e-1);
  EXPECT_NEAR(coarse_area, 200.0 * 120.0, 1e-1);
  SceneGeometry not_a_grid;
  not_a_grid.meshes = {Strip(4, 3)};
  not_a_grid.meshes[0].material = 2;
  EXPECT_FALSE(SplitGround(2, 8, 2, &not_a_grid));
}

TEST(RoadLod, GroundStripsFollowTheShoulderRowsAndEdges) {
  SceneGeometry scene;
  scene.meshes = {ThinRows(Strip(52, 10), 2.0)};  // a shoulder chunk (rows 2 m apart), 25.5 m
  scene.meshes[0].material = 1;
  scene.meshes[0].lod_group = 4;
  scene.meshes[0].lod_level = 1;
  AddGroundStrips(1, 2, 6.f, &scene);
  ASSERT_EQ(scene.meshes.size(), size_t(2));
  const Mesh& strip = scene.meshes[1];
  EXPECT_EQ(strip.material, 2);
  EXPECT_EQ(strip.lod_group, 4);
  EXPECT_EQ(strip.lod_level, 1);
  // Two strips of 25.5 m x 6 m from the outer columns (y = 0 and y = 9) outwards, wound as
  // the shoulder (clockwise from +z in this mirrored test strip), rows shared with it.
  double area = 0.0;
  for (size_t i = 0; i < strip.indices.size(); i += 3) {
    const Eigen::Vector3f& p0 = strip.positions[strip.indices[i]];
    const float z = (strip.positions[strip.indices[i + 1]] - p0)
                        .cross(strip.positions[strip.indices[i + 2]] - p0)
                        .z();
    EXPECT_LT(z, 0.f);
    area -= 0.5 * z;
  }
  EXPECT_NEAR(area, 2 * 25.5 * 6.0, 1e-3);
  for (const Eigen::Vector3f& p : strip.positions) {
    EXPECT_TRUE(p.y() == 0.f || p.y() == -6.f || p.y() == 9.f || p.y() == 15.f) << p.y();
    EXPECT_EQ(std::fmod(p.x(), 2.f) == 0.f || p.x() == 25.5f, true) << p.x();
  }
}

TEST(RoadLod, RefusesMeshesThatAreNotStrips) {
  Mesh skip = Strip(6, 3);
  skip.indices.insert(skip.indices.end(), {0, 1, 6});  // joins rows 0 and 2
  EXPECT_TRUE(ThinRows(skip, 2.0).indices.empty());
  Mesh ragged = Strip(6, 3);
  ragged.positions.pop_back();
  ragged.normals.pop_back();
  ragged.uvs.pop_back();
  EXPECT_TRUE(ThinRows(ragged, 2.0).indices.empty());
}

TEST(RoadLod, GroupsChunksAndAddsLevels) {
  SceneGeometry scene;
  scene.meshes = {Strip(52, 4), Strip(52, 3), Strip(4, 2)};
  scene.meshes[2].material = 7;  // not a road material: untouched
  AddRoadLevels({0}, {2.0, 6.0}, {20.f, 60.f}, &scene);
  ASSERT_EQ(scene.meshes.size(), size_t(7));
  EXPECT_EQ(scene.meshes[0].lod_group, scene.meshes[1].lod_group);  // same stations
  EXPECT_EQ(scene.meshes[2].lod_group, -1);
  for (size_t i = 3; i < 7; ++i) EXPECT_EQ(scene.meshes[i].lod_group, scene.meshes[0].lod_group);
  EXPECT_EQ(scene.meshes[3].lod_level, 1);
  EXPECT_EQ(scene.meshes[4].lod_level, 2);
  EXPECT_EQ(scene.lod_distance_m, (std::vector<float>{20.f, 60.f}));
}

}  // namespace
}  // namespace abslam::sim
