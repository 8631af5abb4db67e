// Writes the scene assets (OBJ + MTL meshes, PNG textures, scene.yaml) of scenes/town,
// scenes/campus and scenes/street. Deterministic: running it twice writes identical bytes.
//   make_scenes <scenes_root>
#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tools/make_scenes/mesh_writer.h"
#include "tools/make_scenes/scene_textures.h"
#include "tools/make_scenes/street_clutter.h"

namespace fs = std::filesystem;
using Eigen::Vector2f;
using Eigen::Vector3f;

namespace abslam::make_scenes {
namespace {

// A texture file of a scene: its name and the generator and seed that paint it.
struct TextureFile {
  const char* name;
  cv::Mat (*paint)(uint32_t seed);
  uint32_t seed;
};

void WriteTextures(const fs::path& dir, std::initializer_list<TextureFile> files) {
  for (const TextureFile& f : files) WritePng(dir / f.name, f.paint(f.seed));
}

// Front quad at y over [x0, x1] x [z0, z1], texture sub-rectangle [u0, u1] x [v0, v1]. Seen
// from the road (from +y) +x is on the viewer's left, so u runs from x1 to x0.
void FrontQuad(MeshWriter& m, int mat, float x0, float x1, float z0, float z1, float y,
               Vector2f uv_lo = {0, 0}, Vector2f uv_hi = {1, 1}) {
  m.Quad(mat, {x1, y, z0}, {x0, y, z0}, {x0, y, z1}, {x1, y, z1}, uv_lo, {uv_hi.x(), uv_lo.y()},
         uv_hi, {uv_lo.x(), uv_hi.y()});
}

// A closed block, every quad counter-clockwise seen from outside (so that the renderer finds
// it closed and culls its back faces; open boxes had every face rasterised): the front face
// (+y) is the facade over [0, h] with a parapet above it up to h + parapet; sides and back in
// the wall material below h and the roof material above; roof on top; bottom at z = 0.
void Block(MeshWriter& m, int facade, int wall, int roof, float w, float depth, float h,
           float parapet, Vector2f facade_uv_hi = {1, 1}) {
  const float x0 = -w / 2, x1 = w / 2, y0 = -depth, y1 = 0.f, zt = h + parapet, tile = 4.f;
  FrontQuad(m, facade, x0, x1, 0, h, 0, {0, 0}, facade_uv_hi);
  FrontQuad(m, roof, x0, x1, h, zt, 0, {0, 0}, {w / tile, parapet / tile});
  for (int band = 0; band < 2; ++band) {
    const int mat = band == 0 ? wall : roof;
    const float za = band == 0 ? 0.f : h, zb = band == 0 ? h : zt;
    const float v0 = za / tile, v1 = zb / tile, ud = depth / tile, uw = w / tile;
    m.Quad(mat, {x0, y0, za}, {x1, y0, za}, {x1, y0, zb}, {x0, y0, zb}, {0, v0}, {uw, v0}, {uw, v1},
           {0, v1});  // back
    m.Quad(mat, {x1, y0, za}, {x1, y1, za}, {x1, y1, zb}, {x1, y0, zb}, {0, v0}, {ud, v0}, {ud, v1},
           {0, v1});  // +x side
    m.Quad(mat, {x0, y1, za}, {x0, y0, za}, {x0, y0, zb}, {x0, y1, zb}, {0, v0}, {ud, v0}, {ud, v1},
           {0, v1});  // -x side
  }
  const float uw = w / tile, ud = depth / tile;
  m.Quad(roof, {x0, y0, zt}, {x1, y0, zt}, {x1, y1, zt}, {x0, y1, zt}, {0, 0}, {uw, 0}, {uw, ud},
         {0, ud});
  m.Quad(wall, {x0, y0, 0}, {x0, y1, 0}, {x1, y1, 0}, {x1, y0, 0}, {0, 0}, {0, ud}, {uw, ud},
         {uw, 0});
}

// How a building is written: `shared` prefixes the texture files it shares with another scene
// (e.g. "../town/"; empty: the files next to the mesh). The facade texture is written next to
// the mesh, in pale render with `light_render`. With `relief` every window gets a sill, a lintel
// and two jambs standing out of the facade and every floor a cornice ledge, so that the sun
// casts their shadows and the near facades carry corners at the scale of a few centimetres.
struct BuildingStyle {
  std::string shared;
  bool relief = false;
  bool light_render = false;
};

// Window frames, sills and floor ledges over the pane rectangles the facade texture paints
// (Facade in scene_textures.cc: pane (px0, py0) - (px1, py1) in its 512 px square).
void Relief(MeshWriter& m, int ledge, float w, float h, int floors, int columns) {
  const int n = 512;
  const int ground_h = n / (floors + 1) + 20;
  const int floor_h = (n - ground_h) / floors, col_w = n / columns;
  const auto x_of = [&](float px) { return w / 2 - px / n * w; };
  const auto z_of = [&](float py) { return h * (1 - py / n); };
  for (int f = 0; f <= floors; ++f) {  // cornices between floors
    const float z = z_of(f * floor_h + 8.f);
    m.Box(ledge, {-w / 2, 0.f, z}, {w / 2, 0.12f, z + 0.12f}, 1.f, true);
  }
  for (int f = 0; f < floors; ++f) {
    for (int c = 0; c < columns; ++c) {
      const float px0 = c * col_w + col_w / 5.f, py0 = f * floor_h + floor_h / 4.f;
      const float px1 = px0 + col_w * 3 / 5.f, py1 = py0 + floor_h / 2.f;
      const float xl = x_of(px1 + 6), xr = x_of(px0 - 6), zb = z_of(py1 + 6), zt = z_of(py0 - 6);
      m.Box(ledge, {x_of(px1 + 12), 0.f, zb - 0.09f}, {x_of(px0 - 12), 0.16f, zb}, 1.f, true);
      m.Box(ledge, {xl - 0.04f, 0.f, zt}, {xr + 0.04f, 0.09f, zt + 0.14f}, 1.f, true);
      m.Box(ledge, {xl, 0.f, zb}, {xl + 0.09f, 0.06f, zt}, 1.f, true);
      m.Box(ledge, {xr - 0.09f, 0.f, zb}, {xr, 0.06f, zt}, 1.f, true);
    }
  }
}

void Building(const fs::path& dir, int k, const BuildingStyle& style = {}) {
  const float widths[] = {12.f, 10.f, 14.f, 11.f};
  const int floors[] = {3, 2, 4, 3};
  const int columns[] = {4, 3, 5, 4};
  const float w = widths[k], depth = 9.f;
  const float h = 3.2f * floors[k] + 4.0f;
  const std::string facade_png = "facade_" + std::to_string(k) + ".png";
  FacadeLayout layout{floors[k], columns[k], true, style.light_render};
  WritePng(dir / facade_png, Facade(layout, 100 + k));
  const std::string& t = style.shared;
  MeshWriter m;
  const int facade = m.AddMaterial({"facade_" + std::to_string(k), facade_png});
  const int side = m.AddMaterial({"wall", t + "side_wall.png"});
  const int roof = m.AddMaterial({"roof", t + "roof.png"});
  const int glass = m.AddMaterial({"window_lit", t + "glass.png"});
  const int sign = m.AddMaterial({"sign", t + "signs.png"});
  const int metal = m.AddMaterial({"metal", t + "metal.png"});
  Block(m, facade, side, roof, w, depth, h, 0.4f);
  if (style.relief) {
    const int ledge = m.AddMaterial({"ledge", t + "side_wall.png", {0.95f, 0.95f, 0.9f}});
    Relief(m, ledge, w, h, floors[k], columns[k]);
  }
  // Lit windows at night: the same panes as the texture, a few centimetres in front.
  const int n = 512;
  const int ground_h = n / (floors[k] + 1) + 20;
  const int floor_h = (n - ground_h) / floors[k], col_w = n / columns[k];
  std::mt19937 rng(200 + k);
  for (int f = 0; f < floors[k]; ++f) {
    for (int c = 0; c < columns[k]; ++c) {
      if (rng() % 5 >= 2) continue;
      const float px0 = c * col_w + col_w / 5.f, py0 = f * floor_h + floor_h / 4.f;
      const float px1 = px0 + col_w * 3 / 5.f, py1 = py0 + floor_h / 2.f;
      const float x0 = w / 2 - px1 / n * w, x1 = w / 2 - px0 / n * w;
      const float z1 = h * (1 - py0 / n), z0 = h * (1 - py1 / n);
      const float u = (rng() % 4) * 0.25f;
      FrontQuad(m, glass, x0, x1, z0, z1, 0.03f, {u, 0}, {u + 0.5f, 1});
    }
  }
  // Shop sign above the ground floor, one of four from the atlas.
  const float zs = h * (1 - float(n - ground_h) / n) - 0.1f;
  const float v0 = 1.f - (k % 4 + 1) * 0.25f;
  FrontQuad(m, sign, -w * 0.35f, w * 0.35f, zs - 0.9f, zs, 0.25f, {0, v0}, {1, v0 + 0.25f});
  m.Box(metal, {-w * 0.35f, 0.0f, zs - 0.9f}, {w * 0.35f, 0.24f, zs}, 1.f, true);
  m.Write(dir, "building_" + std::to_string(k));
}

// Levels of detail (scene.yaml lists them; the renderer switches at 20 and 60 m): level 0 has
// 10-sided tyres with side walls, level 1 (a tyre 4-10 px tall) 6-sided ones, level 2 plain
// 4-sided tyres. The body is the same at every level.
void Car(const fs::path& dir, int k, int level) {
  const Vector3f paints[] = {
      {0.55f, 0.06f, 0.05f}, {0.08f, 0.15f, 0.45f}, {0.7f, 0.7f, 0.7f}, {0.08f, 0.08f, 0.08f}};
  MeshWriter m;
  const int body = m.AddMaterial({"paint", "car_body.png", paints[k]});
  const int tyre = m.AddMaterial({"tyre", "tyre.png"});
  const float l = 4.2f, wd = 1.8f;
  // Body and cabin with atlas UVs: sides from the left half, ends from the right half.
  auto box = [&](float x0, float x1, float z0, float z1, float y0, float y1, Vector2f side_v,
                 Vector2f end_v) {
    const float us = 0.5f;
    m.Quad(body, {x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}, {0, side_v.x()},
           {us, side_v.x()}, {us, side_v.y()}, {0, side_v.y()});
    m.Quad(body, {x1, y0, z0}, {x0, y0, z0}, {x0, y0, z1}, {x1, y0, z1}, {0, side_v.x()},
           {us, side_v.x()}, {us, side_v.y()}, {0, side_v.y()});
    m.Quad(body, {x1, y1, z0}, {x1, y0, z0}, {x1, y0, z1}, {x1, y1, z1}, {0.5f, end_v.x()},
           {1, end_v.x()}, {1, end_v.y()}, {0.5f, end_v.y()});
    m.Quad(body, {x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}, {0.5f, end_v.x()},
           {1, end_v.x()}, {1, end_v.y()}, {0.5f, end_v.y()});
    // Top and bottom wound as the sides (all inwards, as MeshWriter::Box): the box is closed,
    // so the renderer culls its back faces (lighting is two-sided).
    m.Quad(body, {x0, y1, z1}, {x1, y1, z1}, {x1, y0, z1}, {x0, y0, z1}, {0.55f, 0.97f},
           {0.6f, 0.97f}, {0.6f, 0.95f}, {0.55f, 0.95f});
    m.Quad(body, {x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}, {0.55f, 0.95f},
           {0.6f, 0.95f}, {0.6f, 0.97f}, {0.55f, 0.97f});
  };
  box(-l / 2, l / 2, 0.3f, 1.0f, -wd / 2, wd / 2, {0.10f, 0.63f}, {0.10f, 0.53f});
  box(-1.3f, 1.0f, 1.0f, 1.48f, -wd / 2 + 0.1f, wd / 2 - 0.1f, {0.64f, 0.93f}, {0.55f, 0.86f});
  const int sides = level == 0 ? 10 : level == 1 ? 6 : 4;
  for (float x : {-1.35f, 1.35f}) {
    for (float y : {-wd / 2 - 0.02f, wd / 2 - 0.2f}) {
      m.Cylinder(tyre, {x, y, 0.33f}, 'y', 0.33f, 0.22f, sides, 0.5f);
      if (level < 2) m.Disc(tyre, {x, y < 0 ? y : y + 0.22f, 0.33f}, 'y', 0.33f, sides);
    }
  }
  m.Write(dir, "car_" + std::to_string(k) + (level == 0 ? "" : level == 1 ? "_mid" : "_far"));
}

// far: the level beyond 60 m (crown < 20 px): icosahedron crowns and a 4-sided trunk.
void Tree(const fs::path& dir, int k, bool far) {
  MeshWriter m;
  const int bark = m.AddMaterial({"bark", "bark.png"});
  const int leaves = m.AddMaterial(
      {"leaves", "leaves.png", k == 0 ? Vector3f(1, 1, 1) : Vector3f(0.8f, 0.9f, 0.6f)});
  const float trunk = k == 0 ? 2.6f : 2.0f;
  const int sub = far ? 0 : 1;
  m.Cylinder(bark, {0, 0, 0}, 'z', 0.16f, trunk + 0.6f, far ? 4 : 8, 1.f);
  m.Blob(leaves, {0, 0, trunk + 1.5f}, {1.9f, 1.9f, 1.7f}, 0.18f, 300 + k, sub);
  m.Blob(leaves, {0.6f, -0.4f, trunk + 2.6f}, {1.2f, 1.2f, 1.0f}, 0.2f, 310 + k, sub);
  m.Write(dir, "tree_" + std::to_string(k) + (far ? "_far" : ""));
}

// Poles: far (the level beyond 20 m, where a pole is 1-3 px wide) with 3- or 4-sided shafts.
void SignPole(const fs::path& dir, int k, bool far) {
  MeshWriter m;
  const int metal = m.AddMaterial({"metal", "metal.png"});
  const int plate = m.AddMaterial({"sign_plate", "traffic_signs.png"});
  m.Cylinder(metal, {0, 0, 0}, 'z', 0.04f, 2.7f, far ? 3 : 6, 1.f);
  FrontQuad(m, plate, -0.3f, 0.3f, 2.05f, 2.65f, 0.05f, {k * 0.25f, 0}, {k * 0.25f + 0.25f, 1});
  m.Write(dir, "sign_pole_" + std::to_string(k) + (far ? "_far" : ""));
}

void Lamp(const fs::path& dir, const std::string& name, float height, bool far) {
  MeshWriter m;
  const int metal = m.AddMaterial({"metal", "metal.png", {0.5f, 0.55f, 0.6f}});
  const int head = m.AddMaterial({"lamp", "", {0.9f, 0.9f, 0.85f}});
  m.Cylinder(metal, {0, 0, 0}, 'z', 0.08f, height, far ? 4 : 8, 1.f);
  m.Box(metal, {-0.05f, 0, height - 0.2f}, {0.05f, 1.3f, height - 0.1f}, 1.f);
  m.Box(head, {-0.15f, 0.95f, height - 0.35f}, {0.15f, 1.45f, height - 0.2f}, 0.f, true);
  m.Write(dir, name + (far ? "_far" : ""));
}

void Bollard(const fs::path& dir, bool far) {
  MeshWriter m;
  const int metal = m.AddMaterial({"metal", "metal.png", {0.35f, 0.35f, 0.4f}});
  m.Cylinder(metal, {0, 0, 0}, 'z', 0.1f, 0.9f, far ? 4 : 8, 0.5f);
  m.Box(metal, {-0.12f, -0.12f, 0.9f}, {0.12f, 0.12f, 0.95f}, 0.5f);
  m.Write(dir, far ? "bollard_far" : "bollard");
}

void SharedTextures(const fs::path& dir) {
  WriteTextures(dir, {{"metal.png", Metal, 11},
                      {"bark.png", Bark, 12},
                      {"leaves.png", Leaves, 13},
                      {"side_wall.png", SideWall, 14},
                      {"roof.png", Roof, 15},
                      {"glass.png", Glass, 16}});
}

void Town(const fs::path& dir) {
  fs::create_directories(dir);
  SharedTextures(dir);
  WriteTextures(dir, {{"signs.png", Signs, 21},
                      {"car_body.png", CarBody, 22},
                      {"tyre.png", Tyre, 23},
                      {"traffic_signs.png", TrafficSigns, 24}});
  for (int k = 0; k < 4; ++k) Building(dir, k);
  for (int k = 0; k < 4; ++k) {
    for (int level = 0; level < 3; ++level) Car(dir, k, level);
  }
  for (int k = 0; k < 2; ++k) {
    Tree(dir, k, false);
    Tree(dir, k, true);
  }
  for (int k = 0; k < 4; ++k) {
    SignPole(dir, k, false);
    SignPole(dir, k, true);
  }
  Lamp(dir, "lamp", 6.f, false);
  Lamp(dir, "lamp", 6.f, true);
  Bollard(dir, false);
  Bollard(dir, true);
  WriteFileAtomic(
      dir / "scene.yaml",
      R"(# Scene "town": a street lined with buildings (facades, windows, doors, shop signs),
# parked cars, trees, sign poles, bollards and street lamps. Written by tools/make_scenes.
# Asset frame: z up, +y faces the road, x along the road. An asset listed with several meshes
# has levels of detail (nearer than 20 m, to 60 m, beyond). Rows are placed on any route from
# the scenario seed (sim/render/scene_loader.cc); offsets are metres beyond the road edge.
name: town
assets:
  building_0: building_0.obj
  building_1: building_1.obj
  building_2: building_2.obj
  building_3: building_3.obj
  car_0: [car_0.obj, car_0_mid.obj, car_0_far.obj]
  car_1: [car_1.obj, car_1_mid.obj, car_1_far.obj]
  car_2: [car_2.obj, car_2_mid.obj, car_2_far.obj]
  car_3: [car_3.obj, car_3_mid.obj, car_3_far.obj]
  tree_0: [tree_0.obj, tree_0.obj, tree_0_far.obj]
  tree_1: [tree_1.obj, tree_1.obj, tree_1_far.obj]
  sign_0: [sign_pole_0.obj, sign_pole_0_far.obj]
  sign_1: [sign_pole_1.obj, sign_pole_1_far.obj]
  sign_2: [sign_pole_2.obj, sign_pole_2_far.obj]
  sign_3: [sign_pole_3.obj, sign_pole_3_far.obj]
  lamp: [lamp.obj, lamp_far.obj]
  bollard: [bollard.obj, bollard_far.obj]
rows:
  - {assets: [building_0, building_1, building_2, building_3], side: both, offset_m: 5.5, spacing_m: 14.5, probability: 0.95}
  - {assets: [car_0, car_1, car_2, car_3], side: both, offset_m: 1.4, spacing_m: 8.5, jitter_m: 1.5, probability: 0.5, yaw_jitter_deg: 3}
  - {assets: [tree_0, tree_1], side: both, offset_m: 3.4, spacing_m: 15, jitter_m: 3, probability: 0.75}
  - {assets: [sign_0, sign_1, sign_2, sign_3], side: both, offset_m: 0.5, spacing_m: 40, jitter_m: 8, probability: 0.8}
  - {assets: [bollard], side: both, offset_m: 0.35, spacing_m: 6, jitter_m: 1, probability: 0.35}
lamps: {asset: lamp, spacing_m: 28, offset_m: 0.5, height_m: 6.0, head_out_m: 1.2, color: [16, 14, 10], range_m: 25}
)");
}

// Scene "street": the town's street as dense as a residential one (KITTI's): pale rendered
// houses in an unbroken row with window frames, sills and ledges in relief, cars parked along both
// kerbs, front gardens behind fences, garden walls and hedges, bins and bicycles on the pavement,
// more sign poles. Cars, trees, poles, lamps and textures are the town's files (../town/).
void Street(const fs::path& dir) {
  fs::create_directories(dir);
  const std::string town = "../town/";
  for (int k = 0; k < 4; ++k) Building(dir, k, {town, true, true});
  WriteStreetClutter(dir, town);
  WriteFileAtomic(
      dir / "scene.yaml",
      R"(# Scene "street": the town's street at a residential street's density: houses in an
# unbroken row with window frames, sills and ledges in relief, cars parked along both kerbs,
# fences, garden walls and hedges in front of the houses, bins and bicycles on the pavement.
# Written by tools/make_scenes. Cars, trees, poles and lamps are scenes/town's files. Asset
# frame and levels of detail as scenes/town/scene.yaml. clearance_m keeps every footprint
# 0.2 m beyond the road edge, bends included.
name: street
clearance_m: 0.2
assets:
  building_0: building_0.obj
  building_1: building_1.obj
  building_2: building_2.obj
  building_3: building_3.obj
  car_0: [../town/car_0.obj, ../town/car_0_mid.obj, ../town/car_0_far.obj]
  car_1: [../town/car_1.obj, ../town/car_1_mid.obj, ../town/car_1_far.obj]
  car_2: [../town/car_2.obj, ../town/car_2_mid.obj, ../town/car_2_far.obj]
  car_3: [../town/car_3.obj, ../town/car_3_mid.obj, ../town/car_3_far.obj]
  tree_0: [../town/tree_0.obj, ../town/tree_0.obj, ../town/tree_0_far.obj]
  tree_1: [../town/tree_1.obj, ../town/tree_1.obj, ../town/tree_1_far.obj]
  sign_0: [../town/sign_pole_0.obj, ../town/sign_pole_0_far.obj]
  sign_1: [../town/sign_pole_1.obj, ../town/sign_pole_1_far.obj]
  sign_2: [../town/sign_pole_2.obj, ../town/sign_pole_2_far.obj]
  sign_3: [../town/sign_pole_3.obj, ../town/sign_pole_3_far.obj]
  lamp: [../town/lamp.obj, ../town/lamp_far.obj]
  bollard: [../town/bollard.obj, ../town/bollard_far.obj]
  fence: [fence.obj, fence_far.obj]
  garden_wall: [garden_wall.obj, garden_wall_far.obj]
  hedge_0: hedge_0.obj
  hedge_1: hedge_1.obj
  bin_0: bin_0.obj
  bin_1: bin_1.obj
  bicycle: bicycle.obj
rows:
  - {assets: [building_0, building_1, building_2, building_3], side: both, offset_m: 5.5, spacing_m: 14.5, probability: 1.0}
  - {assets: [car_0, car_1, car_2, car_3], side: both, offset_m: 1.4, spacing_m: 5.8, jitter_m: 0.6, probability: 0.85, yaw_jitter_deg: 2}
  - {assets: [fence, garden_wall, hedge_0, hedge_1], side: both, offset_m: 3.8, spacing_m: 4.05, probability: 0.9}
  - {assets: [bin_0, bin_1, bicycle], side: both, offset_m: 2.9, spacing_m: 7, jitter_m: 2, probability: 0.45, yaw_jitter_deg: 8}
  - {assets: [tree_0, tree_1], side: both, offset_m: 2.7, spacing_m: 15, jitter_m: 3, probability: 0.6}
  - {assets: [sign_0, sign_1, sign_2, sign_3], side: both, offset_m: 0.5, spacing_m: 22, jitter_m: 6, probability: 0.8}
  - {assets: [bollard], side: both, offset_m: 0.35, spacing_m: 6, jitter_m: 1, probability: 0.35}
lamps: {asset: lamp, spacing_m: 28, offset_m: 0.5, height_m: 6.0, head_out_m: 1.2, color: [16, 14, 10], range_m: 25}
)");
}

void Campus(const fs::path& dir) {
  fs::create_directories(dir);
  SharedTextures(dir);
  WriteTextures(dir, {{"brick.png", Brick, 31},
                      {"hedge.png", Hedge, 32},
                      {"wood.png", Wood, 33},
                      {"lawn.png", Lawn, 34}});
  for (int k = 0; k < 2; ++k)
    WritePng(dir / ("office_" + std::to_string(k) + ".png"), OfficeFacade(40 + k));
  {
    MeshWriter m;
    const int brick = m.AddMaterial({"brick", "brick.png"});
    const int coping = m.AddMaterial({"roof", "side_wall.png"});
    m.Box(brick, {-3.f, -0.3f, 0.f}, {3.f, 0.f, 1.2f}, 2.f, true);  // closed: back faces culled
    m.Box(coping, {-3.05f, -0.35f, 1.2f}, {3.05f, 0.05f, 1.3f}, 1.f, true);
    m.Write(dir, "wall");
  }
  {
    MeshWriter m;
    const int hedge = m.AddMaterial({"hedge", "hedge.png"});
    m.Box(hedge, {-2.f, -1.f, 0.f}, {2.f, 0.f, 1.1f}, 2.f, true);
    m.Write(dir, "hedge");
  }
  {
    MeshWriter m;
    const int wood = m.AddMaterial({"wood", "wood.png"});
    const int metal = m.AddMaterial({"metal", "metal.png", {0.3f, 0.3f, 0.3f}});
    for (int i = 0; i < 3; ++i)
      m.Box(wood, {-0.9f, -0.45f + i * 0.15f, 0.43f}, {0.9f, -0.33f + i * 0.15f, 0.47f}, 1.f);
    for (int i = 0; i < 2; ++i)
      m.Box(wood, {-0.9f, -0.5f, 0.58f + i * 0.16f}, {0.9f, -0.46f, 0.7f + i * 0.16f}, 1.f);
    for (float x : {-0.75f, 0.75f})
      m.Box(metal, {x - 0.03f, -0.5f, 0.f}, {x + 0.03f, -0.05f, 0.43f}, 0.5f);
    m.Write(dir, "bench");
  }
  {
    MeshWriter m;
    const int metal = m.AddMaterial({"metal", "metal.png", {0.6f, 0.6f, 0.65f}});
    const int tyre = m.AddMaterial({"tyre", "metal.png", {0.05f, 0.05f, 0.05f}});
    for (int i = 0; i < 5; ++i) {
      const float x = -1.6f + 0.8f * i;
      m.Box(metal, {x - 0.02f, -0.4f, 0.f}, {x + 0.02f, -0.36f, 0.8f}, 0.5f);
      m.Box(metal, {x - 0.02f, 0.36f, 0.f}, {x + 0.02f, 0.4f, 0.8f}, 0.5f);
      m.Box(metal, {x - 0.02f, -0.4f, 0.8f}, {x + 0.02f, 0.4f, 0.84f}, 0.5f);
      if (i % 2 == 0) {  // a bike: two wheels and a frame
        for (float y : {-0.55f, 0.5f})
          m.Cylinder(tyre, {x + 0.12f, y, 0.34f}, 'x', 0.33f, 0.04f, 12, 0.5f);
        m.Box(metal, {x + 0.1f, -0.5f, 0.5f}, {x + 0.16f, 0.5f, 0.55f}, 0.5f);
      }
    }
    m.Write(dir, "bike_rack");
  }
  {
    MeshWriter m;
    const int lawn = m.AddMaterial({"lawn", "lawn.png"});
    // 14 cm up: above a kerbed shoulder, hardly floating over flat ground.
    m.Quad(lawn, {-5.f, -6.f, 0.14f}, {5.f, -6.f, 0.14f}, {5.f, 0.f, 0.14f}, {-5.f, 0.f, 0.14f},
           {0, 0}, {2.5f, 0}, {2.5f, 1.5f}, {0, 1.5f});
    m.Write(dir, "lawn");
  }
  for (int k = 0; k < 2; ++k) {
    MeshWriter m;
    const int front =
        m.AddMaterial({"office_" + std::to_string(k), "office_" + std::to_string(k) + ".png"});
    const int side = m.AddMaterial({"wall", "side_wall.png"});
    const int roof = m.AddMaterial({"roof", "roof.png"});
    const float w = k == 0 ? 24.f : 18.f, h = k == 0 ? 10.f : 13.f;
    Block(m, front, side, roof, w, 14.f, h, 0.5f, {w / 12.f, h / 12.f});
    m.Write(dir, "office_" + std::to_string(k));
  }
  for (int k = 0; k < 2; ++k) {
    Tree(dir, k, false);
    Tree(dir, k, true);
  }
  Lamp(dir, "lamp", 4.5f, false);
  Lamp(dir, "lamp", 4.5f, true);
  WriteFileAtomic(
      dir / "scene.yaml",
      R"(# Scene "campus": paths for a ground robot with walls, hedges, benches, lawns, bike racks,
# trees, lamps and office buildings set back. Written by tools/make_scenes.
# Asset frame: z up, +y faces the road, x along the road; offsets in metres beyond the edge.
# An asset listed with several meshes has levels of detail (nearer than 20 m, to 60 m, beyond).
name: campus
assets:
  wall: wall.obj
  hedge: hedge.obj
  bench: bench.obj
  bike_rack: bike_rack.obj
  lawn: lawn.obj
  office_0: office_0.obj
  office_1: office_1.obj
  tree_0: [tree_0.obj, tree_0.obj, tree_0_far.obj]
  tree_1: [tree_1.obj, tree_1.obj, tree_1_far.obj]
  lamp: [lamp.obj, lamp_far.obj]
rows:
  - {assets: [lawn], side: both, offset_m: 2.2, spacing_m: 10.2, probability: 0.9}
  - {assets: [hedge], side: both, offset_m: 0.6, spacing_m: 4.3, probability: 0.65}
  - {assets: [bench], side: left, offset_m: 2.4, spacing_m: 17, jitter_m: 3, probability: 0.8}
  - {assets: [bike_rack], side: right, offset_m: 2.6, spacing_m: 23, jitter_m: 4, probability: 0.8}
  - {assets: [wall], side: both, offset_m: 7.6, spacing_m: 6.2, probability: 0.7}
  - {assets: [tree_0, tree_1], side: both, offset_m: 5.0, spacing_m: 11, jitter_m: 3, probability: 0.8}
  - {assets: [office_0, office_1], side: both, offset_m: 13, spacing_m: 28, jitter_m: 2, probability: 0.85}
lamps: {asset: lamp, spacing_m: 24, offset_m: 0.3, height_m: 4.5, head_out_m: 1.2, color: [12, 11, 9], range_m: 20}
)");
}

}  // namespace
}  // namespace abslam::make_scenes

int main(int argc, char** argv) {
  if (argc != 2) {
    spdlog::error("usage: make_scenes <scenes_root>");
    return 2;
  }
  try {
    const fs::path root = argv[1];
    abslam::make_scenes::Town(root / "town");
    abslam::make_scenes::Campus(root / "campus");
    abslam::make_scenes::Street(root / "street");
  } catch (const abslam::InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
