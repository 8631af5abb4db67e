// The renderer draws exactly the pinhole of calib.yaml: a marker at a known 3D point lands
// where K and the ground-truth pose project it (OpenCV pixel centres).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "render_test_util.h"
#include "sim/render/gl_renderer.h"

namespace abslam::sim {
namespace {

// A square marker of side `size_m`, fronto-parallel to the camera, centred at p_in_world.
SceneGeometry Marker(const Rigid3d& world_from_cam, const Eigen::Vector3d& p_in_world,
                     double size_m) {
  SceneGeometry g;
  Material m;
  m.base_color = Eigen::Vector3f::Zero();
  m.emissive = Eigen::Vector3f::Constant(50.f);
  g.materials.push_back(m);
  Mesh mesh;
  const Eigen::Matrix3d r = world_from_cam.RotationMatrix();
  const Eigen::Vector3d ax = r.col(0) * size_m / 2, ay = r.col(1) * size_m / 2;
  const Eigen::Vector3d corners[4] = {p_in_world - ax - ay, p_in_world + ax - ay,
                                      p_in_world + ax + ay, p_in_world - ax + ay};
  for (const Eigen::Vector3d& c : corners) {
    mesh.positions.push_back(c.cast<float>());
    mesh.normals.push_back((-r.col(2)).cast<float>());
    mesh.uvs.emplace_back(0.f, 0.f);
  }
  mesh.indices = {0, 1, 2, 0, 2, 3};
  g.meshes.push_back(mesh);
  return g;
}

struct Case {
  PinholeCamera camera;
  Rigid3d world_from_cam;
  Eigen::Vector3d p_in_cam;
};

TEST(Projection, MarkerCentroidMatchesPinhole) {
  std::vector<Case> cases;
  PinholeCamera off_centre = testing::TestCamera();
  off_centre.fx = 300.0;
  off_centre.fy = 310.0;
  off_centre.cx = 330.3;
  off_centre.cy = 228.7;
  const Rigid3d level = testing::CameraAt(10.0, 0.3, 1.6, -5.0);
  const Rigid3d turned = testing::CameraAt(20.0, -1.0, 1.4, 3.0, 25.0);
  for (const PinholeCamera& cam : {testing::TestCamera(), off_centre}) {
    for (const Rigid3d& pose : {level, turned}) {
      for (const Eigen::Vector3d& p :
           {Eigen::Vector3d(0.0, 0.0, 8.0), Eigen::Vector3d(2.13, -0.71, 9.3),
            Eigen::Vector3d(-3.37, 0.55, 7.1), Eigen::Vector3d(4.4, 0.5, 6.05)}) {
        cases.push_back({cam, pose, p});
      }
    }
  }
  for (const Case& c : cases) {
    RendererOptions o = testing::Options("none");
    o.camera = c.camera;
    o.noise_sigma = 0.0;
    o.shot_noise = false;
    o.vignetting = false;
    const Eigen::Vector3d p_in_world = c.world_from_cam * c.p_in_cam;
    o.extra_geometry = Marker(c.world_from_cam, p_in_world, 0.6);
    SceneRenderer renderer(o, testing::StraightRoad());
    const cv::Mat img = renderer.RenderExposure({c.world_from_cam}, 0);
    ASSERT_EQ(img.type(), CV_8UC1);
    ASSERT_EQ(img.cols, c.camera.width);
    const Eigen::Vector2d expected = *c.camera.Project(c.p_in_cam);
    // The marker is fronto-parallel: its image is the axis-aligned box [u0, u1] x [v0, v1].
    // The rasteriser fills exactly the pixels whose centre (integer u, v) lies inside, so the
    // expected centroid is the mean of those integers; a half-pixel convention error moves
    // the box edges across pixel centres and shows up as a 0.5 px shift.
    const double half_u = c.camera.fx * 0.3 / c.p_in_cam.z(),
                 half_v = c.camera.fy * 0.3 / c.p_in_cam.z();
    const double eu = (std::ceil(expected.x() - half_u) + std::floor(expected.x() + half_u)) / 2;
    const double ev = (std::ceil(expected.y() - half_v) + std::floor(expected.y() + half_v)) / 2;
    // Centroid of saturated pixels near the expected spot.
    const int r = 40;
    double sx = 0, sy = 0, n = 0;
    for (int y = std::max(0, int(expected.y()) - r); y < std::min(img.rows, int(expected.y()) + r);
         ++y) {
      for (int x = std::max(0, int(expected.x()) - r);
           x < std::min(img.cols, int(expected.x()) + r); ++x) {
        if (img.at<uint8_t>(y, x) == 255) {
          sx += x;
          sy += y;
          n += 1;
        }
      }
    }
    ASSERT_GT(n, 100) << "marker not drawn near " << expected.transpose();
    // 0.2 px, not tighter: the clang ASan build rasterises a box edge that sits on a pixel
    // centre to the other side (0.105 px measured); a half-pixel error still shows as 0.5 px.
    EXPECT_NEAR(sx / n, eu, 0.2) << "at " << expected.transpose();
    EXPECT_NEAR(sy / n, ev, 0.2) << "at " << expected.transpose();
    EXPECT_NEAR(sx / n, expected.x(), 0.5);  // the requirement
    EXPECT_NEAR(sy / n, expected.y(), 0.5);
  }
}

TEST(Projection, DepthIsMetricZ) {
  RendererOptions o = testing::Options("none");
  const Rigid3d pose = testing::CameraAt(0.0, 0.0, 1.6, 0.0);
  o.extra_geometry = Marker(pose, pose * Eigen::Vector3d(0.5, -0.3, 12.5), 1.0);
  SceneRenderer renderer(o, testing::StraightRoad());
  const cv::Mat depth = renderer.RenderDepth(pose);
  ASSERT_EQ(depth.type(), CV_32F);
  const Eigen::Vector2d uv = *o.camera.Project({0.5, -0.3, 12.5});
  EXPECT_NEAR(depth.at<float>(int(std::lround(uv.y())), int(std::lround(uv.x()))), 12.5, 1e-3);
  // Road pixel straight below the horizon: z of the flat ground seen at row v.
  const int v = 400, u = 320;
  const Eigen::Vector3d ray = o.camera.Unproject({double(u), double(v)});
  const double z_expected = 1.6 / ray.y();  // camera 1.6 m above z = 0, level
  EXPECT_NEAR(depth.at<float>(v, u), z_expected, 0.01 * z_expected);
  EXPECT_EQ(depth.at<float>(10, 320), 0.f);  // sky
}

TEST(Projection, MatrixMapsPixelCentres) {
  PinholeCamera cam = testing::TestCamera();
  const Eigen::Matrix4d p = ProjectionFromPinhole(cam, 0.1, 100.0);
  const Eigen::Vector4d c = p * Eigen::Vector4d(1.0, -2.0, 5.0, 1.0);
  const double x_window = (c.x() / c.w() + 1) / 2 * cam.width;
  const double y_window = (c.y() / c.w() + 1) / 2 * cam.height;
  const Eigen::Vector2d uv = *cam.Project({1.0, -2.0, 5.0});
  EXPECT_NEAR(x_window, uv.x() + 0.5, 1e-9);
  EXPECT_NEAR(y_window, uv.y() + 0.5, 1e-9);
}

}  // namespace
}  // namespace abslam::sim
