#include <gtest/gtest.h>

#include <cmath>

#include "slam/geometry/camera.h"
#include "slam/geometry/point_alignment.h"
#include "slam/geometry/rigid3.h"
#include "slam/util/error.h"

namespace abslam {
namespace {

TEST(Rigid3d, InverseComposesToIdentity) {
  const Rigid3d b_from_a(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(0.5, -1.0, 2.0));
  const Rigid3d id = b_from_a * b_from_a.Inverse();
  EXPECT_LT(RotationAngle(id.rotation), 1e-12);
  EXPECT_LT(id.translation.norm(), 1e-12);
  const Eigen::Vector3d p(1, 2, 3);
  EXPECT_LT((b_from_a.Inverse() * (b_from_a * p) - p).norm(), 1e-12);
}

TEST(Sim3d, InverseAndApply) {
  const Sim3d s(2.5, Eigen::Quaterniond(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ())),
                Eigen::Vector3d(1, 0, -2));
  const Eigen::Vector3d p(0.3, -0.2, 4.0);
  EXPECT_LT((s.Inverse() * (s * p) - p).norm(), 1e-12);
  EXPECT_NEAR((s * p - s * Eigen::Vector3d::Zero()).norm(), 2.5 * p.norm(), 1e-12);
}

// Points of a known similarity: every scale estimate recovers it exactly; a fixed scale keeps
// the rotation and centres the translation; a set shrunk by noise-free pairs keeps its scale.
TEST(AlignPoints, RecoversAKnownSimilarity) {
  const Sim3d truth(
      2.5, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
      Eigen::Vector3d(0.8, -0.2, 1.5));
  std::vector<Eigen::Vector3d> source, target;
  for (int i = 0; i < 20; ++i) {
    source.emplace_back(std::sin(1.3 * i), std::cos(0.7 * i) * 2.0, 0.1 * i);
    target.push_back(truth * source.back());
  }
  for (AlignScale scale : {AlignScale::kUmeyama, AlignScale::kHorn}) {
    const PointAlignment a = AlignPoints(source, target, scale);
    EXPECT_FALSE(a.degenerate);
    EXPECT_NEAR(a.target_from_source.scale, 2.5, 1e-9);
    EXPECT_LT(RotationAngle(a.target_from_source.rotation.conjugate() * truth.rotation), 1e-9);
    EXPECT_LT((a.target_from_source.translation - truth.translation).norm(), 1e-9);
  }
  const PointAlignment fixed = AlignPoints(source, target, AlignScale::kFixed);
  EXPECT_EQ(fixed.target_from_source.scale, 1.0);
  EXPECT_LT(RotationAngle(fixed.target_from_source.rotation.conjugate() * truth.rotation), 1e-9);
  // Collinear points are flagged; coincident ones have no Umeyama scale, Horn's is 1.
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_TRUE(AlignPoints(line, line, AlignScale::kHorn).degenerate);
  const std::vector<Eigen::Vector3d> same(3, Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(AlignPoints(same, line, AlignScale::kUmeyama), InputError);
  EXPECT_EQ(AlignPoints(same, line, AlignScale::kHorn).target_from_source.scale, 1.0);
  EXPECT_THROW(AlignPoints(same, {}, AlignScale::kFixed), InputError);
}

TEST(PinholeCamera, ProjectUnprojectAndDistortionRoundTrip) {
  PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90.0);
  EXPECT_DOUBLE_EQ(cam.fx, 320.0);
  EXPECT_DOUBLE_EQ(cam.cx, 319.5);
  const Eigen::Vector3d p(0.4, -0.3, 2.0);
  const Eigen::Vector2d uv = *cam.Project(p);
  EXPECT_LT((cam.Unproject(uv) * 2.0 - p).norm(), 1e-12);
  EXPECT_FALSE(cam.Project(Eigen::Vector3d(0, 0, -1)).has_value());
  cam.dist = {-0.28, 0.07, 2e-4, -1e-4, 0.0};
  const Eigen::Vector2d d = cam.Distort(uv);
  EXPECT_LT((cam.Undistort(d) - uv).norm(), 1e-6);
}

TEST(PinholeCamera, EquidistantDistortsByTheRayAngle) {
  PinholeCamera cam = PinholeCamera::FromHfov(640, 480, 90.0);
  cam.model = DistortionModel::kEquidistant;
  EXPECT_TRUE(cam.HasDistortion());
  // A ray 45 deg off the axis: ideal radius f tan 45 = f, equidistant radius f pi / 4.
  const Eigen::Vector2d ideal(cam.cx + cam.fx, cam.cy);
  EXPECT_NEAR(cam.Distort(ideal).x() - cam.cx, cam.fx * M_PI / 4, 1e-9);
  cam.dist = {0.05, -0.01, 0.002, -0.0005, 0.0};
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(10, 20), Eigen::Vector2d(600, 470),
                                    Eigen::Vector2d(320, 240), Eigen::Vector2d(1500, -900)}) {
    EXPECT_LT((cam.Undistort(cam.Distort(uv)) - uv).norm(), 1e-6) << uv.transpose();
  }
  // Barrel: the distorted radius is shorter than the ideal one.
  EXPECT_LT(cam.Distort({1500, 240}).x(), 1500.0);
}

}  // namespace
}  // namespace abslam
