// Street clutter assets (street_clutter.h). Asset frame as every scene asset: z up, +y faces the
// road, x along the road, the origin on the ground at the row's offset; everything stands at
// y <= 0.2 m, so nothing reaches towards the road beyond the row's offset.
#include "tools/make_scenes/street_clutter.h"

#include <Eigen/Geometry>

#include "tools/make_scenes/mesh_writer.h"
#include "tools/make_scenes/scene_textures.h"

namespace abslam::make_scenes {
namespace fs = std::filesystem;
using Eigen::Vector2f;
using Eigen::Vector3f;

namespace {

constexpr float kSegment = 4.f;  // length of a fence, wall or hedge segment (m)

// A flat bar of width `thick` in the x-z plane at y from (ax, az) to (bx, bz): a bicycle tube.
void Bar(MeshWriter& m, int mat, Vector2f a, Vector2f b, float thick, float y) {
  const Vector2f d = (b - a).normalized();
  const Vector2f n = Vector2f(-d.y(), d.x()) * (thick / 2);
  const Vector2f p0 = a - n, p1 = b - n, p2 = b + n, p3 = a + n;
  m.Quad(mat, {p0.x(), y, p0.y()}, {p1.x(), y, p1.y()}, {p2.x(), y, p2.y()}, {p3.x(), y, p3.y()},
         {0, 0}, {1, 0}, {1, 1}, {0, 1});
}

// Vertical slats along x every `pitch` from z0 to z1, `width` wide, at y in [y0, y1]: closed
// boxes near, single front quads far (2 instead of 10 triangles, seen from one side).
void Slats(MeshWriter& m, int mat, float pitch, float width, float z0, float z1, float y0, float y1,
           bool far) {
  const int count = static_cast<int>(kSegment / pitch);
  for (int i = 0; i < count; ++i) {
    const float x = -kSegment / 2 + (i + 0.5f) * pitch;
    if (far) {
      m.Quad(mat, {x + width / 2, y1, z0}, {x - width / 2, y1, z0}, {x - width / 2, y1, z1},
             {x + width / 2, y1, z1}, {0, 0}, {0.1f, 0}, {0.1f, 1}, {0, 1});
    } else {
      m.Box(mat, {x - width / 2, y0, z0}, {x + width / 2, y1, z1}, 1.f, true);
    }
  }
}

// Picket fence: posts every 2 m, two rails behind, pickets every 14 cm in front of them.
void Fence(const fs::path& dir, bool far) {
  MeshWriter m;
  const int wood = m.AddMaterial({"fence", "wood.png", {0.9f, 0.9f, 0.85f}});
  for (float x : {-2.f, 0.f, 2.f}) m.Box(wood, {x - 0.05f, -0.1f, 0}, {x + 0.05f, 0, 1.15f}, 1.f);
  for (float z : {0.25f, 0.8f}) m.Box(wood, {-2.f, -0.1f, z}, {2.f, -0.04f, z + 0.08f}, 1.f);
  Slats(m, wood, 0.14f, 0.075f, 0.06f, 1.02f, -0.04f, -0.01f, far);
  m.Write(dir, far ? "fence_far" : "fence");
}

// Low brick garden wall with a coping and a metal railing of bars every 12 cm.
void GardenWall(const fs::path& dir, const std::string& shared, bool far) {
  MeshWriter m;
  const int brick = m.AddMaterial({"garden_brick", "brick.png"});
  const int coping = m.AddMaterial({"coping", shared + "side_wall.png"});
  const int metal = m.AddMaterial({"railing", shared + "metal.png", {0.2f, 0.2f, 0.22f}});
  m.Box(brick, {-2.f, -0.3f, 0}, {2.f, 0, 0.55f}, 2.f, true);
  m.Box(coping, {-2.02f, -0.33f, 0.55f}, {2.02f, 0.03f, 0.62f}, 1.f, true);
  m.Box(metal, {-2.f, -0.18f, 1.12f}, {2.f, -0.12f, 1.17f}, 1.f, true);
  Slats(m, metal, 0.12f, 0.025f, 0.62f, 1.12f, -0.165f, -0.14f, far);
  m.Write(dir, far ? "garden_wall_far" : "garden_wall");
}

void HedgeRow(const fs::path& dir, int k) {
  MeshWriter m;
  const int hedge = m.AddMaterial(
      {"hedge", "hedge.png", k == 0 ? Vector3f(1, 1, 1) : Vector3f(0.8f, 0.95f, 0.7f)});
  const float height = k == 0 ? 1.2f : 1.7f, depth = k == 0 ? 0.8f : 1.0f;
  m.Box(hedge, {-kSegment / 2, -depth, 0}, {kSegment / 2, 0, height}, 2.f, true);
  m.Write(dir, "hedge_" + std::to_string(k));
}

// Wheelie bin: body, overhanging lid, handle, two wheels at the back.
void Bin(const fs::path& dir, const std::string& shared, int k) {
  MeshWriter m;
  const int body =
      m.AddMaterial({"bin", shared + "metal.png",
                     k == 0 ? Vector3f(0.12f, 0.28f, 0.15f) : Vector3f(0.3f, 0.3f, 0.32f)});
  const int tyre = m.AddMaterial({"tyre", shared + "tyre.png"});
  m.Box(body, {-0.29f, -0.72f, 0.06f}, {0.29f, 0, 0.95f}, 1.f, true);
  m.Box(body, {-0.31f, -0.76f, 0.95f}, {0.31f, 0.03f, 1.0f}, 1.f, true);
  m.Box(body, {-0.25f, -0.8f, 0.9f}, {0.25f, -0.76f, 0.94f}, 1.f, true);
  for (float x : {-0.27f, 0.27f}) m.Cylinder(tyre, {x, -0.68f, 0.1f}, 'x', 0.1f, 0.05f, 8, 0.5f);
  m.Write(dir, "bin_" + std::to_string(k));
}

// Bicycle parked along the kerb: dark tyres with grey rims, a diamond frame of flat tubes,
// saddle and handlebar.
void Bicycle(const fs::path& dir, const std::string& shared) {
  MeshWriter m;
  const int frame = m.AddMaterial({"bike_frame", shared + "metal.png", {0.5f, 0.08f, 0.06f}});
  const int tyre = m.AddMaterial({"tyre", shared + "tyre.png"});
  const int rim = m.AddMaterial({"rim", shared + "metal.png", {0.6f, 0.6f, 0.62f}});
  const Vector2f rear(-0.52f, 0.34f), front(0.52f, 0.34f), bb(0.f, 0.3f), seat(-0.16f, 0.86f),
      head(0.36f, 0.88f), bars(0.32f, 1.02f), saddle(-0.19f, 0.96f);
  for (const Vector2f& c : {rear, front}) {
    m.Disc(tyre, {c.x(), 0.0f, c.y()}, 'y', 0.34f, 16);
    m.Disc(rim, {c.x(), 0.006f, c.y()}, 'y', 0.29f, 16);
    m.Disc(tyre, {c.x(), 0.012f, c.y()}, 'y', 0.05f, 8);
  }
  const float y = 0.02f, t = 0.04f;
  for (const auto& [a, b] : {std::pair{rear, bb},
                             {rear, seat},
                             {seat, bb},
                             {seat, head},
                             {head, bb},
                             {head, front},
                             {head, bars},
                             {seat, saddle}}) {
    Bar(m, frame, a, b, t, y);
  }
  Bar(m, tyre, saddle + Vector2f(-0.1f, 0), saddle + Vector2f(0.1f, 0), 0.06f, y + 0.004f);
  Bar(m, frame, bars + Vector2f(-0.08f, 0), bars + Vector2f(0.06f, 0), 0.035f, y);
  m.Write(dir, "bicycle");
}

}  // namespace

void WriteStreetClutter(const fs::path& dir, const std::string& shared) {
  WritePng(dir / "wood.png", Wood(51));
  WritePng(dir / "brick.png", Brick(52));
  WritePng(dir / "hedge.png", Hedge(53));
  for (bool far : {false, true}) {
    Fence(dir, far);
    GardenWall(dir, shared, far);
  }
  for (int k = 0; k < 2; ++k) {
    HedgeRow(dir, k);
    Bin(dir, shared, k);
  }
  Bicycle(dir, shared);
}

}  // namespace abslam::make_scenes
