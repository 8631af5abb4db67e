// The committed "street" scene placed along a road: the same seed gives the same geometry, the
// rows give the densities scene.yaml asks for, and nothing below head height stands on the
// drivable width of the road.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "sim/render/scene_description.h"
#include "sim/render/scene_loader.h"
#include "sim/render/synthetic_road.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

const char* kStreet = ABSLAM_SOURCE_DIR "/scenes/street";

// A straight 300 m, then a right-angle corner and 100 m more.
RoadGeometry Route() { return MakeSyntheticRoad({{0, 0}, {300, 0}, {320, 20}, {320, 120}}); }

// Instances of the assets whose level-0 meshes use a texture whose file name ends in `file`.
int Instances(const PlacedScene& s, const std::string& file) {
  int n = 0;
  for (const Mesh& m : s.geometry.meshes) {
    const int t = s.geometry.materials.at(m.material).texture;
    if (t < 0 || m.lod_level != 0) continue;
    const std::string& name = s.geometry.textures.at(t).name;
    if (name.size() >= file.size() &&
        name.compare(name.size() - file.size(), file.size(), file) == 0)
      ++n;
  }
  return n;
}

TEST(StreetScene, SameSeedSameGeometryOtherSeedOther) {
  const RoadGeometry road = Route();
  const PlacedScene a = LoadAndPlaceScene(kStreet, road, Appearance{}, 3);
  const PlacedScene b = LoadAndPlaceScene(kStreet, road, Appearance{}, 3);
  const PlacedScene c = LoadAndPlaceScene(kStreet, road, Appearance{}, 4);
  ASSERT_EQ(a.geometry.meshes.size(), b.geometry.meshes.size());
  for (size_t i = 0; i < a.geometry.meshes.size(); ++i) {
    ASSERT_EQ(a.geometry.meshes[i].positions, b.geometry.meshes[i].positions) << "mesh " << i;
  }
  bool differs = a.geometry.meshes.size() != c.geometry.meshes.size();
  for (size_t i = 0; !differs && i < a.geometry.meshes.size(); ++i) {
    differs = a.geometry.meshes[i].positions != c.geometry.meshes[i].positions;
  }
  EXPECT_TRUE(differs) << "seeds 3 and 4 place the street identically";
}

TEST(StreetScene, RowsHaveTheirDensity) {
  // Straight road only: 2 sides x 300 m.
  const RoadGeometry road = MakeSyntheticRoad({{0, 0}, {300, 0}});
  const PlacedScene s = LoadAndPlaceScene(kStreet, road, Appearance{}, 0);
  // Houses in an unbroken row: every 14.5 m on both sides, each facade one mesh.
  int facades = 0;
  for (int k = 0; k < 4; ++k) facades += Instances(s, "facade_" + std::to_string(k) + ".png");
  EXPECT_GE(facades, 2 * 20);
  EXPECT_LE(facades, 2 * 21);
  // Cars with probability 0.85 every 5.8 m: 88 expected (binomial sd 6).
  const int cars = Instances(s, "car_body.png");
  EXPECT_GE(cars, 70);
  EXPECT_LE(cars, 105);
  // Front-garden boundaries with probability 0.9 every 4.05 m, a quarter of them picket fences
  // (wood.png), a quarter garden walls (brick.png), half hedges: 133 boundaries expected.
  const int fences = Instances(s, "street/wood.png"), walls = Instances(s, "street/brick.png");
  const int hedges = Instances(s, "street/hedge.png");
  EXPECT_GE(fences + walls + hedges, 115);
  EXPECT_LE(fences + walls + hedges, 148);
  EXPECT_GT(fences, 15);
  EXPECT_GT(walls, 15);
  EXPECT_GT(hedges, 40);
}

TEST(StreetScene, NothingStandsOnTheDrivableWidth) {
  const RoadGeometry road = Route();
  const PlacedScene s = LoadAndPlaceScene(kStreet, road, Appearance{}, 0);
  const double half_width = road.road_width_m / 2;
  int checked = 0;
  double nearest = 1e9;
  for (const Mesh& m : s.geometry.meshes) {
    for (const Eigen::Vector3f& p : m.positions) {
      if (p.z() >= kFootprintHeightM) continue;  // lamp arms and tree crowns may overhang
      double best = 1e30;
      for (const CenterlineSample& c : road.centerline) {
        best = std::min(best, (p.cast<double>() - c.position).head<2>().squaredNorm());
      }
      if (std::sqrt(best) < half_width + 0.2) {
        const int t = s.geometry.materials.at(m.material).texture;
        ADD_FAILURE() << (t >= 0 ? s.geometry.textures[t].name : "untextured") << " at "
                      << p.transpose() << ": " << std::sqrt(best) << " m from the centreline";
      }
      nearest = std::min(nearest, std::sqrt(best));
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000);
  // scene.yaml's clearance_m: 0.2 m beyond the road edge, the corner's inside included.
  EXPECT_GE(nearest, half_width + 0.2 - 1e-3) << "something stands on the road";
}

TEST(StreetScene, NegativeClearanceIsAnInputErrorNamingTheKey) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("abslam-street-clearance-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.yaml") << "name: bad\nclearance_m: -0.5\n";
  try {
    ParseSceneDescription(dir / "scene.yaml");
    ADD_FAILURE() << "a negative clearance_m was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("clearance_m"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace abslam::sim
