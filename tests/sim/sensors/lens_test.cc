// Lens models and the remap stage: round trips, the fold-over check, and known 3D points found
// in the remapped image where LensModel::Project puts them.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "sim/sensors/lens_model.h"
#include "sim/sensors/lens_remap.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

LensModel RadTanLens() {
  return LensModel::FromPinhole(PinholeCamera::FromHfov(640, 480, 100.0),
                                LensType::kRadialTangential, {-0.28, 0.07, 0.0008, -0.0005, 0.0});
}
LensModel FisheyeLens() {
  // fx 320: the corners are 71.6 deg off the axis.
  return LensModel::FromPinhole(PinholeCamera::FromHfov(640, 480, 90.0), LensType::kEquidistant,
                                {0.02, -0.01, 0.003, -0.001, 0.0});
}

TEST(LensModel, ProjectUnprojectRoundTrip) {
  for (const LensModel& lens : {RadTanLens(), FisheyeLens()}) {
    double worst = 0.0;
    for (int v = 0; v < lens.intrinsics.height; v += 37) {
      for (int u = 0; u < lens.intrinsics.width; u += 41) {
        const auto ray = lens.Unproject(Eigen::Vector2d(u, v));
        ASSERT_TRUE(ray.has_value()) << LensTypeName(lens.type) << " " << u << " " << v;
        const auto uv = lens.Project(3.0 * *ray);
        ASSERT_TRUE(uv.has_value());
        worst = std::max(worst, (*uv - Eigen::Vector2d(u, v)).norm());
      }
    }
    EXPECT_LT(worst, 1e-7) << LensTypeName(lens.type);
  }
}

TEST(LensModel, BothModelsMatchTheSlamCamera) {
  for (const LensModel& lens : {RadTanLens(), FisheyeLens()}) {
    const PinholeCamera cam = lens.ToSlamCamera();
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(1.3, -0.7, 2.0), Eigen::Vector3d(-0.9, 0.6, 1.0)}) {
      const Eigen::Vector2d ideal = *cam.Project(p);
      EXPECT_LT((cam.Distort(ideal) - *lens.Project(p)).norm(), 1e-9);
      EXPECT_LT((cam.Undistort(*lens.Project(p)) - ideal).norm(), 1e-6);
    }
  }
}

TEST(LensModel, RejectsFoldingCoefficients) {
  LensModel lens = RadTanLens();
  EXPECT_NO_THROW(lens.Check("camera.distortion"));
  lens.coeffs = {-0.6, 0.0, 0.0, 0.0, 0.0};  // r (1 - 0.6 r^2) peaks at r = 0.75 < corner 1.5
  try {
    lens.Check("camera.distortion");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.distortion"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("monotonic"), std::string::npos);
  }
  LensModel fish = FisheyeLens();
  fish.coeffs = {-0.5, 0.0, 0.0, 0.0, 0.0};
  EXPECT_THROW(fish.Check("camera.distortion"), InputError);
}

// A blob drawn in the wide render around the ray of a 3D point: a Gaussian in the render's
// pixels is locally affine-distorted by the remap, so its centre stays where the point projects.
// Both render scales (1: the centre sampled 1:1; auto: the output's pixel count) and both
// lookups (float maps; the fixed-point maps of the camera model).
TEST(LensRemap, KnownPointsLandWhereTheModelProjectsThem) {
  for (const LensModel& lens : {RadTanLens(), FisheyeLens()})
    for (const double scale : {1.0, 0.0})
      for (const bool fixed_point : {false, true}) {
        LensRemapOptions o;
        o.render_scale = scale;
        const LensRemap remap(lens, o);
        const PinholeCamera& rc = remap.render_camera();
        EXPECT_GT(rc.width / rc.fx, lens.intrinsics.width / lens.intrinsics.fx);  // a wider view
        if (scale == 0.0) {
          EXPECT_LT(remap.render_scale(), 1.0);
          EXPECT_GE(remap.render_scale(), kAutoRenderScaleMin);
          // The 71 deg fisheye would keep the output's pixel count at 0.5: it stops at the floor.
          if (lens.type == LensType::kEquidistant) {
            EXPECT_DOUBLE_EQ(remap.render_scale(), kAutoRenderScaleMin);
          }
          // The output's pixel count, unless the scale stops at its lower bound.
          if (remap.render_scale() > kAutoRenderScaleMin) {
            EXPECT_LE(double(rc.width) * rc.height,
                      1.03 * lens.intrinsics.width * lens.intrinsics.height);
          }
        }
        std::vector<Eigen::Vector3d> points;
        for (double x : {-2.6, -1.1, 0.0, 0.9, 2.4})
          for (double y : {-1.5, -0.4, 0.3, 1.4}) points.emplace_back(x, y, 2.5 + 0.2 * x);
        cv::Mat render(rc.height, rc.width, CV_32F, cv::Scalar(0.f));
        const double sigma = 1.6 * remap.render_scale();  // 1.6 output pixels at the centre
        for (const auto& p : points) {
          const Eigen::Vector2d c = *rc.Project(p);
          for (int v = int(c.y()) - 8; v <= int(c.y()) + 8; ++v)
            for (int u = int(c.x()) - 8; u <= int(c.x()) + 8; ++u)
              if (u >= 0 && v >= 0 && u < rc.width && v < rc.height)
                render.at<float>(v, u) +=
                    float(std::exp(-((u - c.x()) * (u - c.x()) + (v - c.y()) * (v - c.y())) /
                                   (2 * sigma * sigma)));
        }
        cv::Mat out;
        if (fixed_point) {
          remap.Apply(render, &out);
        } else {
          out = remap.Apply(render);
        }
        ASSERT_EQ(out.cols, lens.intrinsics.width);
        int found = 0;
        double worst = 0.0;
        for (const auto& p : points) {
          const Eigen::Vector2d uv = *lens.Project(p);
          if (!(uv.x() > 6 && uv.y() > 6 && uv.x() < lens.intrinsics.width - 7 &&
                uv.y() < lens.intrinsics.height - 7))
            continue;
          // Intensity-weighted centroid over a window around the brightest pixel near uv.
          double sw = 0, su = 0, sv = 0;
          for (int v = int(uv.y()) - 5; v <= int(uv.y()) + 5; ++v)
            for (int u = int(uv.x()) - 5; u <= int(uv.x()) + 5; ++u) {
              const double w = out.at<float>(v, u);
              sw += w;
              su += w * u;
              sv += w * v;
            }
          ASSERT_GT(sw, 0.5);
          worst = std::max(worst, (Eigen::Vector2d(su / sw, sv / sw) - uv).norm());
          ++found;
        }
        EXPECT_GE(found, 16) << LensTypeName(lens.type) << " scale " << scale;
        EXPECT_LT(worst, 0.1) << LensTypeName(lens.type) << " scale " << scale << " fixed "
                              << fixed_point;
      }
}

TEST(LensRemap, PinholeIsTheIdentity) {
  const LensModel lens =
      LensModel::FromPinhole(PinholeCamera::FromHfov(64, 48, 90.0), LensType::kPinhole, {});
  LensRemapOptions o;
  o.margin_px = 1;
  const LensRemap remap(lens, o);
  cv::Mat render(remap.render_camera().height, remap.render_camera().width, CV_32F);
  cv::randu(render, 0.f, 1.f);
  const cv::Mat out = remap.Apply(render);
  const int ox = (remap.render_camera().width - 64) / 2,
            oy = (remap.render_camera().height - 48) / 2;
  EXPECT_GT(ox, 0);
  EXPECT_LT(cv::norm(out, render(cv::Rect(ox, oy, 64, 48)), cv::NORM_INF), 1e-4);
}

}  // namespace
}  // namespace abslam::sim
