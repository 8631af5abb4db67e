// Rolling shutter: each band of rows is drawn with its own pose, so a vertical bar seen by a
// yawing camera leans by the image motion between the first and the last row.
#include <gtest/gtest.h>

#include "render_test_util.h"

namespace abslam::sim {
namespace {

// Centroid column of saturated pixels in rows [r0, r1).
double BarColumn(const cv::Mat& img, int r0, int r1) {
  double sx = 0, n = 0;
  for (int y = r0; y < r1; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      if (img.at<uint8_t>(y, x) == 255) {
        sx += x;
        n += 1;
      }
    }
  }
  return n > 0 ? sx / n : -1.0;
}

TEST(RollingShutter, VerticalBarLeansByTheRowMotion) {
  RendererOptions o = testing::Options("none");
  o.noise_sigma = 0.0;
  o.shot_noise = false;
  o.vignetting = false;
  const Rigid3d centre = testing::CameraAt(0.0, 0.0, 1.6, 0.0);
  // A bar 0.2 m wide, 7.5 m tall, 10 m ahead, facing the camera.
  SceneGeometry g;
  Material m;
  m.base_color = Eigen::Vector3f::Zero();
  m.emissive = Eigen::Vector3f::Constant(50.f);
  g.materials.push_back(m);
  Mesh bar;
  for (const Eigen::Vector3d& c :
       {Eigen::Vector3d(-0.1, -6.0, 10.0), Eigen::Vector3d(0.1, -6.0, 10.0),
        Eigen::Vector3d(0.1, 1.55, 10.0), Eigen::Vector3d(-0.1, 1.55, 10.0)}) {
    bar.positions.push_back((centre * c).cast<float>());
    bar.normals.emplace_back(-1.f, 0.f, 0.f);
    bar.uvs.emplace_back(0.f, 0.f);
  }
  bar.indices = {0, 1, 2, 0, 2, 3};
  g.meshes.push_back(bar);
  o.extra_geometry = g;
  SceneRenderer renderer(o, testing::StraightRoad());
  const int bands = 48;
  const double total_yaw_deg = 2.0;  // from the first to the last band
  std::vector<std::vector<Rigid3d>> poses;
  for (int b = 0; b < bands; ++b) {
    const double yaw = total_yaw_deg * (b + 0.5) / bands - total_yaw_deg / 2;
    poses.push_back({testing::CameraAt(0.0, 0.0, 1.6, 0.0, yaw)});
  }
  const cv::Mat img = renderer.RenderRollingShutter(poses, 0);
  const double top = BarColumn(img, 60, 70), bottom = BarColumn(img, 270, 280);
  ASSERT_GT(top, 0);
  ASSERT_GT(bottom, 0);
  // Camera yawing left (positive yaw about world z) moves the bar right in the image.
  const double rows = 210.0, px_per_deg = o.camera.fx * M_PI / 180;
  const double expected = total_yaw_deg / 480.0 * rows * px_per_deg;
  EXPECT_NEAR(bottom - top, expected, 1.0) << "top " << top << " bottom " << bottom;
  // A global shutter (one band) keeps the bar vertical.
  const cv::Mat global = renderer.RenderRollingShutter({{centre}}, 1);
  EXPECT_NEAR(BarColumn(global, 270, 280) - BarColumn(global, 60, 70), 0.0, 0.2);
}

}  // namespace
}  // namespace abslam::sim
