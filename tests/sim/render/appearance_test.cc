// Scenes and appearance: feature spread for ORB, exposure blur, night, snow, determinism and
// bad scene input. Frames are rendered on the synthetic road with the committed scenes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "render_test_util.h"
#include "sim/render/procedural.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

namespace fs = std::filesystem;

RoadGeometry TestRoute() {
  return MakeSyntheticRoad({{-30.0, 0.0}, {120.0, 0.0}, {200.0, 50.0}, {230.0, 130.0}});
}

// Camera in the right lane, 1.6 m up, pitched down 5 deg, looking along the route.
Rigid3d PoseAlong(const RoadGeometry& road, double s_m) {
  const CenterlineSample* best = &road.centerline.front();
  for (const CenterlineSample& c : road.centerline) {
    if (std::abs(c.s_m - s_m) < std::abs(best->s_m - s_m)) best = &c;
  }
  const Eigen::Vector3d left(-best->tangent.y(), best->tangent.x(), 0.0);
  const Eigen::Vector3d p = best->position - 1.75 * left;
  const double yaw = std::atan2(best->tangent.y(), best->tangent.x()) * 180 / M_PI;
  return testing::CameraAt(p.x(), p.y(), 1.6, -5.0, yaw);
}

double GradientEnergy(const cv::Mat& img) {
  cv::Mat gx, gy;
  cv::Sobel(img, gx, CV_32F, 1, 0);
  cv::Sobel(img, gy, CV_32F, 0, 1);
  return cv::mean(gx.mul(gx) + gy.mul(gy))[0];
}

void ExpectFeatureSpread(const std::string& scene) {
  RendererOptions o = testing::Options(scene);
  const RoadGeometry road = TestRoute();
  SceneRenderer renderer(o, road);
  cv::Ptr<cv::ORB> orb = cv::ORB::create(5000);
  for (double s : {10.0, 45.0, 80.0, 115.0, 150.0, 185.0, 220.0}) {
    const cv::Mat img = renderer.RenderExposure({PoseAlong(road, s)}, static_cast<int64_t>(s));
    std::vector<cv::KeyPoint> kps;
    orb->detect(img, kps);
    if (const char* dump = std::getenv("ABSLAM_RENDER_TEST_DUMP")) {  // for looking at frames
      cv::imwrite(std::string(dump) + "/" + scene + "_" + std::to_string(int(s)) + ".png", img);
    }
    EXPECT_GE(kps.size(), 1000u) << scene << " at s = " << s;
    // 4 x 4 grid over the lower two thirds of the image.
    int cells[4][4] = {};
    const double y0 = img.rows / 3.0, ch = (img.rows - y0) / 4.0, cw = img.cols / 4.0;
    for (const cv::KeyPoint& k : kps) {
      if (k.pt.y < y0) continue;
      const int r = std::min(3, int((k.pt.y - y0) / ch)), c = std::min(3, int(k.pt.x / cw));
      ++cells[r][c];
    }
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_GT(cells[r][c], 0) << scene << " at s = " << s << ": empty cell " << r << "," << c;
      }
    }
  }
}

TEST(Scenes, TownCarriesFeaturesEverywhere) { ExpectFeatureSpread("town"); }
TEST(Scenes, CampusCarriesFeaturesEverywhere) { ExpectFeatureSpread("campus"); }

// Sub-frame poses over an exposure of exposure_ms centred on t = 0: 10 m/s forward and a
// pitch rate of 30 deg/s, as when the car crosses a bump.
std::vector<Rigid3d> ExposurePoses(const Rigid3d& mid, double exposure_ms, int subframes) {
  if (exposure_ms <= 0) return {mid};
  std::vector<Rigid3d> poses;
  for (int k = 0; k < subframes; ++k) {
    const double t = (k + 0.5) / subframes * exposure_ms * 1e-3 - exposure_ms * 0.5e-3;
    const Eigen::Matrix3d pitch =
        Eigen::AngleAxisd(30.0 * M_PI / 180 * t, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d forward = mid.RotationMatrix().col(2);
    poses.emplace_back(Eigen::Matrix3d(mid.RotationMatrix() * pitch),
                       mid.translation + 10.0 * t * forward);
  }
  return poses;
}

void ExpectBlurGrowsWithExposure(const std::string& blur) {
  RendererOptions o = testing::Options("town");
  o.noise_sigma = 0.0;
  o.shot_noise = false;
  o.blur = blur;
  const RoadGeometry road = TestRoute();
  SceneRenderer renderer(o, road);
  const Rigid3d mid = PoseAlong(road, 40.0);
  double previous = 1e30;
  for (double exposure_ms : {0.0, 4.0, 8.0, 16.0}) {
    const cv::Mat img = renderer.RenderExposure(ExposurePoses(mid, exposure_ms, 16), 7);
    const double energy = GradientEnergy(img);
    EXPECT_LT(energy, 0.97 * previous) << blur << ": exposure " << exposure_ms << " ms";
    previous = energy;
  }
}

TEST(Exposure, BlurGrowsWithExposureRendered) { ExpectBlurGrowsWithExposure("render"); }
TEST(Exposure, BlurGrowsWithExposureReprojected) { ExpectBlurGrowsWithExposure("reproject"); }

// The fast reprojection blur stays close to rendering every sub-frame.
TEST(Exposure, ReprojectionMatchesRenderedBlur) {
  const RoadGeometry road = TestRoute();
  cv::Mat img[2];
  for (int k = 0; k < 2; ++k) {
    RendererOptions o = testing::Options("town");
    o.noise_sigma = 0.0;
    o.shot_noise = false;
    o.blur = k == 0 ? "render" : "reproject";
    SceneRenderer renderer(o, road);
    img[k] = renderer.RenderExposure(ExposurePoses(PoseAlong(road, 40.0), 8.0, 8), 7);
  }
  cv::Mat diff;
  cv::absdiff(img[0], img[1], diff);
  EXPECT_LT(cv::mean(diff)[0], 2.0);
  const double e0 = GradientEnergy(img[0]), e1 = GradientEnergy(img[1]);
  EXPECT_NEAR(e1 / e0, 1.0, 0.1) << "rendered " << e0 << " reprojected " << e1;
}

TEST(Conditions, NightIsDarkerAndNoisierThanDay) {
  const RoadGeometry road = TestRoute();
  const Rigid3d pose = PoseAlong(road, 40.0);
  double mean[2], noise[2];
  for (int night = 0; night < 2; ++night) {
    RendererOptions o = testing::Options("town");
    o.time_of_day = night ? "night" : "day";
    cv::Mat frames[2];
    for (int k = 0; k < 2; ++k) {  // fresh renderers: same metered gain, different noise
      SceneRenderer renderer(o, road);
      frames[k] = renderer.RenderExposure({pose}, 10 + k);
    }
    cv::Mat diff;
    cv::subtract(frames[0], frames[1], diff, cv::noArray(), CV_32F);
    cv::Scalar m, sd;
    cv::meanStdDev(diff, m, sd);
    mean[night] = cv::mean(frames[0])[0];
    noise[night] = sd[0] / std::sqrt(2.0);
  }
  EXPECT_LT(mean[1], 0.75 * mean[0]) << "day " << mean[0] << " night " << mean[1];
  EXPECT_GT(noise[1], 1.3 * noise[0]) << "day " << noise[0] << " night " << noise[1];
}

TEST(Conditions, SnowMakesTheGroundBrighter) {
  const RoadGeometry road = TestRoute();
  const Rigid3d pose = PoseAlong(road, 40.0);
  double ground[2];
  for (int snow = 0; snow < 2; ++snow) {
    RendererOptions o = testing::Options("town");
    o.weather = snow ? "snow" : "clear";
    SceneRenderer renderer(o, road);
    const cv::Mat img = renderer.RenderExposure({pose}, 3);
    ground[snow] = cv::mean(img(cv::Rect(0, img.rows * 2 / 3, img.cols, img.rows / 3)))[0];
  }
  EXPECT_GT(ground[1], ground[0] + 20.0) << "clear " << ground[0] << " snow " << ground[1];
}

// The sun's shadows darken part of the scene to its sky light (a few times darker) and brighten
// nothing; the frames stay deterministic.
TEST(Conditions, SunShadowsDarkenPartOfTheSceneOnly) {
  const RoadGeometry road = TestRoute();
  const Rigid3d pose = PoseAlong(road, 40.0);
  cv::Mat img[3];
  for (int k = 0; k < 3; ++k) {
    RendererOptions o = testing::Options("town");
    o.shadows = k > 0;
    o.noise_sigma = 0.0;
    o.shot_noise = false;
    SceneRenderer renderer(o, road);
    img[k] = renderer.RenderExposure({pose}, 3);
  }
  EXPECT_EQ(cv::norm(img[1], img[2], cv::NORM_INF), 0.0);
  int darker = 0, brighter = 0, lit = 0;
  for (int y = 0; y < img[0].rows; ++y) {
    for (int x = 0; x < img[0].cols; ++x) {
      const int a = img[0].at<uint8_t>(y, x), b = img[1].at<uint8_t>(y, x);
      lit += a > 40;
      darker += a > 40 && b < 0.7 * a;
      brighter += b > a + 1;
    }
  }
  const double n = double(img[0].total());
  EXPECT_GT(darker / n, 0.05) << "shadowed fraction " << darker / n << " of " << lit / n;
  EXPECT_LT(brighter / n, 0.001) << brighter;
}

// The asphalt's grain scales with surface_grain (the cracks, patches and lines stay): 1 is the
// default texture.
TEST(Scenes, RoadGrainScalesTheAsphaltTexture) {
  const cv::Mat standard = MakeRoadSurface(2, 7.0, 64.0, 3);
  EXPECT_EQ(cv::norm(standard, MakeRoadSurface(2, 7.0, 64.0, 3, 1.0), cv::NORM_INF), 0.0);
  double fine[3];
  const double grains[3] = {1.0, 0.35, 0.0};
  for (int k = 0; k < 3; ++k) {
    cv::Mat grey, f, smooth;
    cv::cvtColor(MakeRoadSurface(2, 7.0, 64.0, 3, grains[k]), grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(f, CV_32F);
    cv::GaussianBlur(f, smooth, cv::Size(0, 0), 2.0);
    cv::Scalar m, sd;
    cv::meanStdDev(f - smooth, m, sd);
    fine[k] = sd[0];
  }
  EXPECT_LT(fine[1], 0.7 * fine[0]) << fine[0] << " " << fine[1];
  EXPECT_LT(fine[2], 0.85 * fine[1]) << fine[1] << " " << fine[2];
}

TEST(Determinism, EveryEffectOnGivesIdenticalFrames) {
  const RoadGeometry road = TestRoute();
  for (const char* weather : {"rain", "snow"}) {
    std::vector<cv::Mat> runs[2];
    for (int run = 0; run < 2; ++run) {
      RendererOptions o = testing::Options("town");
      o.time_of_day = "night";
      o.weather = weather;
      o.seed = 42;
      SceneRenderer renderer(o, road);
      for (int k = 0; k < 3; ++k) {
        runs[run].push_back(
            renderer.RenderExposure(ExposurePoses(PoseAlong(road, 30.0 + k), 8.0, 8), k));
      }
      runs[run].push_back(renderer.RenderDepth(PoseAlong(road, 33.0)));
    }
    for (size_t k = 0; k < runs[0].size(); ++k) {
      ASSERT_EQ(runs[0][k].size(), runs[1][k].size());
      EXPECT_EQ(cv::norm(runs[0][k], runs[1][k], cv::NORM_INF), 0.0) << weather << " frame " << k;
    }
  }
}

// A scene folder in the build tree with the given files.
fs::path MakeScene(const std::string& name,
                   const std::vector<std::pair<std::string, std::string>>& files) {
  const fs::path dir = fs::path(ABSLAM_BINARY_DIR) / "test_scenes" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [file, content] : files) std::ofstream(dir / file) << content;
  return dir;
}

std::string ErrorOf(const fs::path& dir) {
  RendererOptions o = testing::Options(dir.filename().string());
  o.scenes_root = dir.parent_path();
  try {
    SceneRenderer renderer(o, testing::StraightRoad());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kBoxObj =
    "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 1 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 1 0\n"
    "usemtl paint\nf 1/1/1 2/2/1 3/3/1\n";

TEST(BadInput, MissingSceneFolderIsNamed) {
  const std::string e = ErrorOf(fs::path(ABSLAM_BINARY_DIR) / "test_scenes" / "no-such-scene");
  EXPECT_NE(e.find("no-such-scene"), std::string::npos) << e;
}

TEST(BadInput, BrokenMeshIsNamed) {
  const fs::path dir =
      MakeScene("broken-mesh", {{"scene.yaml", "assets: {a: bad.obj}\nrows:\n  - {assets: [a]}\n"},
                                {"bad.obj", "v 0 0\nf 1 2 9999\n\x01\x02garbage"}});
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("bad.obj"), std::string::npos) << e;
}

TEST(BadInput, MissingTextureIsNamed) {
  const fs::path dir =
      MakeScene("missing-texture", {{"scene.yaml", "assets: {a: box.obj}\n"},
                                    {"box.obj", kBoxObj},
                                    {"box.mtl", "newmtl paint\nKd 1 1 1\nmap_Kd gone.png\n"}});
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("gone.png"), std::string::npos) << e;
}

TEST(BadInput, UnknownDescriptionKeyIsNamed) {
  const fs::path dir = MakeScene(
      "bad-key", {{"scene.yaml", "assets: {a: box.obj}\nrows:\n  - {assets: [a], spacing: 3}\n"},
                  {"box.obj", kBoxObj},
                  {"box.mtl", "newmtl paint\nKd 1 1 1\n"}});
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("rows[0].spacing"), std::string::npos) << e;
}

TEST(BadInput, MissingDescriptionIsNamed) {
  const fs::path dir = MakeScene("no-description", {{"readme.txt", "nothing"}});
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("scene.yaml"), std::string::npos) << e;
}

}  // namespace
}  // namespace abslam::sim

namespace abslam::sim {
namespace {

TEST(Output, ColourFramesAreBgrWithABlueSky) {
  const RoadGeometry road = TestRoute();
  RendererOptions o = testing::Options("town");
  o.grey = false;
  SceneRenderer renderer(o, road);
  for (int blur = 0; blur < 2; ++blur) {
    const cv::Mat img = renderer.RenderExposure(blur ? ExposurePoses(PoseAlong(road, 40.0), 8.0, 8)
                                                     : std::vector<Rigid3d>{PoseAlong(road, 40.0)},
                                                1);
    ASSERT_EQ(img.type(), CV_8UC3);
    const cv::Scalar sky = cv::mean(img(cv::Rect(280, 5, 80, 30)));
    EXPECT_GT(sky[0], sky[2] + 10) << "blue " << sky[0] << " red " << sky[2];
  }
}

}  // namespace
}  // namespace abslam::sim
