// PnP RANSAC and DLT triangulation against exact synthetic truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "slam/solve/pnp.h"
#include "slam/solve/triangulation.h"

namespace abslam {
namespace {

Eigen::Matrix3d TestK() {
  Eigen::Matrix3d K;
  K << 520, 0, 319.5, 0, 510, 239.5, 0, 0, 1;
  return K;
}

struct PnpData {
  Rigid3d cam_from_world;
  std::vector<Eigen::Vector3d> p_in_world;
  std::vector<Eigen::Vector2d> uv;
  std::vector<bool> is_outlier;
};

PnpData MakeData(int n, double noise_px, double outlier_ratio, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  PnpData d;
  d.cam_from_world = Rigid3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.3, -1, 0.2).normalized())),
      Eigen::Vector3d(0.4, -0.2, 1.5));
  const Rigid3d world_from_cam = d.cam_from_world.Inverse();
  const Eigen::Matrix3d K = TestK();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d pix(u01(rng) * 639, u01(rng) * 479);
    const Eigen::Vector3d p_cam = K.inverse() * pix.homogeneous() * (3.0 + 7.0 * u01(rng));
    d.p_in_world.push_back(world_from_cam * p_cam);
    d.uv.push_back(pix + noise_px * Eigen::Vector2d(gauss(rng), gauss(rng)));
    const bool out = u01(rng) < outlier_ratio;
    if (out) d.uv.back() = Eigen::Vector2d(u01(rng) * 639, u01(rng) * 479);
    d.is_outlier.push_back(out);
  }
  return d;
}

TEST(SolvePnpRansac, ExactWithOutliers) {
  const PnpData d = MakeData(200, 0.0, 0.3, 1);
  const auto r = SolvePnpRansac(TestK(), d.p_in_world, d.uv);
  ASSERT_TRUE(r.has_value());
  EXPECT_LT(RotationAngle(r->cam_from_world.rotation * d.cam_from_world.rotation.conjugate()),
            1e-9);
  EXPECT_LT((r->cam_from_world.translation - d.cam_from_world.translation).norm(), 1e-8);
  int true_inliers = 0;
  for (bool o : d.is_outlier) true_inliers += !o;
  // Every true inlier is found; an outlier may fall within 2.5 px by chance only rarely.
  int found_true = 0;
  for (int i : r->inliers) found_true += !d.is_outlier[i];
  EXPECT_EQ(found_true, true_inliers);
  EXPECT_LE(static_cast<int>(r->inliers.size()), true_inliers + 2);
}

TEST(SolvePnpRansac, NoisyWithOutliers) {
  const PnpData d = MakeData(300, 0.7, 0.4, 2);
  const auto r = SolvePnpRansac(TestK(), d.p_in_world, d.uv);
  ASSERT_TRUE(r.has_value());
  EXPECT_LT(RotationAngle(r->cam_from_world.rotation * d.cam_from_world.rotation.conjugate()),
            0.2 * M_PI / 180);
  EXPECT_LT((r->cam_from_world.translation - d.cam_from_world.translation).norm(), 0.02);
  EXPECT_GT(static_cast<int>(r->inliers.size()), 150);
}

TEST(SolvePnpRansac, DeterministicAndSeeded) {
  const PnpData d = MakeData(200, 1.0, 0.4, 3);
  PnpRansacOptions o;
  o.seed = 42;
  const auto a = SolvePnpRansac(TestK(), d.p_in_world, d.uv, o);
  const auto b = SolvePnpRansac(TestK(), d.p_in_world, d.uv, o);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->cam_from_world.rotation.coeffs(), b->cam_from_world.rotation.coeffs());
  EXPECT_EQ(a->cam_from_world.translation, b->cam_from_world.translation);
  EXPECT_EQ(a->inliers, b->inliers);
}

TEST(SolvePnpRansac, AllOutliersFails) {
  PnpData d = MakeData(100, 0.0, 1.0, 4);
  EXPECT_FALSE(SolvePnpRansac(TestK(), d.p_in_world, d.uv).has_value());
  d.uv.resize(5);
  d.p_in_world.resize(5);
  EXPECT_FALSE(SolvePnpRansac(TestK(), d.p_in_world, d.uv).has_value());  // fewer than min_inliers
}

TEST(TriangulateDlt, Exact) {
  const Eigen::Matrix3d K = TestK();
  const Rigid3d cam1_from_world(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY())),
      Eigen::Vector3d(0.1, 0, 0));
  const Rigid3d cam2_from_world(
      Eigen::Quaterniond(Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY())),
      Eigen::Vector3d(-0.5, 0.1, 0.2));
  const Eigen::Matrix<double, 3, 4> P1 = K * cam1_from_world.ToMatrix3x4();
  const Eigen::Matrix<double, 3, 4> P2 = K * cam2_from_world.ToMatrix3x4();
  const Eigen::Vector3d p(0.3, -0.4, 6.0);
  const Eigen::Vector2d uv1 = (K * (cam1_from_world * p)).hnormalized();
  const Eigen::Vector2d uv2 = (K * (cam2_from_world * p)).hnormalized();
  const auto x = TriangulateDlt(P1, P2, uv1, uv2);
  ASSERT_TRUE(x.has_value());
  EXPECT_LT((*x - p).norm(), 1e-9);
}

TEST(TriangulateDlt, DegenerateIsEmpty) {
  const Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  EXPECT_FALSE(TriangulateDlt(P, P, Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 4)).has_value());
}

}  // namespace
}  // namespace abslam
