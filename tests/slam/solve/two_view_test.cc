// Two-view initialisation on exact synthetic geometry: a general 3D scene (F path) and a planar
// scene (H path), exact and with pixel noise and outliers; weak parallax must be refused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <random>

#include "slam/solve/epipolar.h"
#include "slam/solve/two_view.h"
#include "spdlog/spdlog.h"

namespace abslam {
namespace {

constexpr double kDeg = M_PI / 180.0;
// SOLVE_DEBUG=1 prints the model scores and hypothesis counts.
const bool kDebug = [] {
  if (std::getenv("SOLVE_DEBUG")) spdlog::set_level(spdlog::level::debug);
  return true;
}();

Eigen::Matrix3d TestK() {
  Eigen::Matrix3d K;
  K << 500, 0, 319.5, 0, 500, 239.5, 0, 0, 1;
  return K;
}

struct Scene {
  std::vector<Eigen::Vector3d> p_in_cam1;
  std::vector<Eigen::Vector2d> uv1, uv2;
  std::vector<bool> is_outlier;
};

Eigen::Vector2d Project(const Eigen::Matrix3d& K, const Eigen::Vector3d& p) {
  return (K * p).hnormalized();
}

// Points in front of camera 1, inside both images. planar: on a tilted plane.
Scene MakeScene(const Rigid3d& cam2_from_cam1, int n, bool planar, double noise_px,
                double outlier_ratio, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Matrix3d K = TestK();
  Scene s;
  // A ground-like plane seen obliquely (3 m below the camera's view line at the centre).
  const Eigen::Vector3d plane_n = Eigen::Vector3d(0.1, -0.8, 0.6).normalized();
  while (static_cast<int>(s.uv1.size()) < n) {
    const Eigen::Vector2d pix(u01(rng) * 639, u01(rng) * 479);
    const Eigen::Vector3d ray = K.inverse() * pix.homogeneous();
    const double depth = planar ? 3.0 / plane_n.dot(ray) : 4.0 + 6.0 * u01(rng);
    const Eigen::Vector3d p1 = ray * depth;
    const Eigen::Vector3d p2 = cam2_from_cam1 * p1;
    if (p2.z() <= 0.1) continue;
    const Eigen::Vector2d pix2 = Project(K, p2);
    if (pix2.x() < 0 || pix2.y() < 0 || pix2.x() > 639 || pix2.y() > 479) continue;
    s.p_in_cam1.push_back(p1);
    s.uv1.push_back(pix + noise_px * Eigen::Vector2d(gauss(rng), gauss(rng)));
    s.uv2.push_back(pix2 + noise_px * Eigen::Vector2d(gauss(rng), gauss(rng)));
    s.is_outlier.push_back(false);
  }
  const int n_out = static_cast<int>(outlier_ratio * n);
  for (int i = 0; i < n_out; ++i) {
    const int k = static_cast<int>(rng() % static_cast<uint64_t>(n));
    s.uv2[k] = Eigen::Vector2d(u01(rng) * 639, u01(rng) * 479);
    s.is_outlier[k] = true;
  }
  return s;
}

Rigid3d Motion(double angle_deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * kDeg, axis.normalized())), t);
}

double RotErrDeg(const Rigid3d& a, const Rigid3d& b) {
  return RotationAngle(a.rotation * b.rotation.conjugate()) / kDeg;
}
double DirErrDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

// Fraction of triangulated inliers whose point (scaled by the true baseline) lies near the truth.
double PointAccuracy(const TwoViewResult& r, const Scene& s, double true_baseline, double tol_rel) {
  int good = 0, total = 0;
  for (size_t i = 0; i < s.uv1.size(); ++i) {
    if (!r.triangulated[i] || s.is_outlier[i]) continue;
    ++total;
    const Eigen::Vector3d p = r.p_in_cam1[i] * true_baseline;
    if ((p - s.p_in_cam1[i]).norm() < tol_rel * s.p_in_cam1[i].norm()) ++good;
  }
  return total > 0 ? static_cast<double>(good) / total : 0.0;
}

TEST(TwoView, GeneralSceneExactUsesFundamental) {
  const Rigid3d truth = Motion(8.0, {0.1, 1.0, 0.05}, Eigen::Vector3d(-0.8, 0.05, 0.15));
  const Scene s = MakeScene(truth, 300, false, 0.0, 0.0, 1);
  const auto r = ReconstructTwoView(TestK(), s.uv1, s.uv2);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->used_homography);
  EXPECT_LT(RotErrDeg(r->cam2_from_cam1, truth), 1e-6);
  EXPECT_LT(DirErrDeg(r->cam2_from_cam1.translation, truth.translation), 1e-6);
  EXPECT_NEAR(r->cam2_from_cam1.translation.norm(), 1.0, 1e-12);
  EXPECT_GT(r->num_triangulated, 290);
  EXPECT_GT(r->parallax_deg, 1.0);
  EXPECT_GT(PointAccuracy(*r, s, truth.translation.norm(), 1e-6), 0.99);
}

TEST(TwoView, GeneralSceneNoisyWithOutliers) {
  const Rigid3d truth = Motion(8.0, {0.1, 1.0, 0.05}, Eigen::Vector3d(-0.8, 0.05, 0.15));
  const Scene s = MakeScene(truth, 400, false, 0.5, 0.1, 2);
  const auto r = ReconstructTwoView(TestK(), s.uv1, s.uv2);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->used_homography);
  EXPECT_LT(RotErrDeg(r->cam2_from_cam1, truth), 0.1);
  EXPECT_LT(DirErrDeg(r->cam2_from_cam1.translation, truth.translation), 1.0);
  int outliers_triangulated = 0;
  for (size_t i = 0; i < s.uv1.size(); ++i)
    outliers_triangulated += s.is_outlier[i] && r->triangulated[i];
  EXPECT_LT(outliers_triangulated, 4);
  EXPECT_GT(r->num_triangulated, 300);
  EXPECT_GT(PointAccuracy(*r, s, truth.translation.norm(), 0.1), 0.9);
}

// At 1 px noise (= sigma) the 0.9 * inliers rule refuses some pairs, as in ORB-SLAM3, which then
// tries the next frame; what is returned must still be right.
TEST(TwoView, GeneralSceneOnePixelNoise) {
  const Rigid3d truth = Motion(8.0, {0.1, 1.0, 0.05}, Eigen::Vector3d(-0.8, 0.05, 0.15));
  int accepted = 0;
  for (uint64_t seed = 10; seed < 16; ++seed) {
    SCOPED_TRACE(seed);
    const Scene s = MakeScene(truth, 300, false, 1.0, 0.1, seed);
    const auto r = ReconstructTwoView(TestK(), s.uv1, s.uv2);
    if (!r) continue;
    ++accepted;
    EXPECT_FALSE(r->used_homography);
    EXPECT_LT(RotErrDeg(r->cam2_from_cam1, truth), 0.8);
    EXPECT_LT(DirErrDeg(r->cam2_from_cam1.translation, truth.translation), 6.0);
  }
  EXPECT_GE(accepted, 4);
}

// On a plane F = [e]x H fits as well as H for any epipole e, and its point-to-line error is 1-D,
// so SF > SH: measured RH 0.39-0.48 here with noise, exactly 0.5 without. ORB-SLAM3's RH > 0.5
// rule then picks F, whose decomposition is refused (never a wrong motion). Both ways to reach the
// H path are tested: ORB-SLAM's earlier ratio 0.40, and the fallback option.
TEST(TwoView, PlanarSceneHomographyPath) {
  const Rigid3d truth = Motion(6.0, {0.2, 1.0, -0.1}, Eigen::Vector3d(-1.0, 0.2, 0.1));
  for (const double noise : {0.0, 0.5, 1.0}) {
    for (const bool use_fallback : {false, true}) {
      SCOPED_TRACE(testing::Message() << "noise " << noise << " fallback " << use_fallback);
      const Scene s = MakeScene(truth, 300, true, noise, noise > 0 ? 0.1 : 0.0, 3);
      TwoViewOptions o;
      if (use_fallback) {
        o.fallback_to_other_model = true;
      } else {
        o.homography_ratio = 0.4;
      }
      const auto r = ReconstructTwoView(TestK(), s.uv1, s.uv2, o);
      if (!use_fallback && noise != 0.5) {
        // Exact data: RH = 0.5 up to rounding; at 1 px RH ~0.38 < 0.40. A result must be right.
        if (!r) continue;
      }
      ASSERT_TRUE(r.has_value());
      EXPECT_TRUE(r->used_homography);
      EXPECT_LT(RotErrDeg(r->cam2_from_cam1, truth),
                noise == 0.0 ? 1e-6 : (noise < 0.7 ? 0.1 : 0.4));
      EXPECT_LT(DirErrDeg(r->cam2_from_cam1.translation, truth.translation),
                noise == 0.0 ? 1e-6 : 1.0);
      EXPECT_NEAR(r->cam2_from_cam1.translation.norm(), 1.0, 1e-12);
      EXPECT_GT(r->num_triangulated, noise > 0.7 ? 180 : 250);
      EXPECT_GT(PointAccuracy(*r, s, truth.translation.norm(), noise == 0.0 ? 1e-6 : 0.05), 0.9);
    }
  }
}

TEST(TwoView, PlanarSceneDefaultIsNeverWrong) {
  const Rigid3d truth = Motion(6.0, {0.2, 1.0, -0.1}, Eigen::Vector3d(-1.0, 0.2, 0.1));
  for (const double noise : {0.0, 0.5}) {
    const Scene s = MakeScene(truth, 300, true, noise, 0.0, 3);
    const auto r = ReconstructTwoView(TestK(), s.uv1, s.uv2);
    if (r.has_value()) {
      EXPECT_LT(RotErrDeg(r->cam2_from_cam1, truth), noise == 0.0 ? 1e-6 : 0.2);
      EXPECT_LT(DirErrDeg(r->cam2_from_cam1.translation, truth.translation),
                noise == 0.0 ? 1e-6 : 1.0);
    }
  }
}

TEST(TwoView, WeakParallaxIsRefused) {
  // 4 cm sideways at 4-10 m: parallax well under 1 degree.
  const Rigid3d truth = Motion(2.0, {0, 1, 0}, Eigen::Vector3d(-0.04, 0, 0));
  const Scene s = MakeScene(truth, 300, false, 0.3, 0.0, 4);
  EXPECT_FALSE(ReconstructTwoView(TestK(), s.uv1, s.uv2).has_value());
  // Pure rotation: no parallax at all.
  const Scene rot =
      MakeScene(Motion(5.0, {0, 1, 0}, Eigen::Vector3d::Zero()), 300, false, 0.3, 0.0, 5);
  EXPECT_FALSE(ReconstructTwoView(TestK(), rot.uv1, rot.uv2).has_value());
}

TEST(TwoView, TooFewMatchesIsRefused) {
  const Rigid3d truth = Motion(8.0, {0.1, 1.0, 0.05}, Eigen::Vector3d(-0.8, 0.05, 0.15));
  const Scene s = MakeScene(truth, 40, false, 0.0, 0.0, 6);  // fewer than min_triangulated = 50
  EXPECT_FALSE(ReconstructTwoView(TestK(), s.uv1, s.uv2).has_value());
}

TEST(TwoView, Deterministic) {
  const Rigid3d truth = Motion(8.0, {0.1, 1.0, 0.05}, Eigen::Vector3d(-0.8, 0.05, 0.15));
  const Scene s = MakeScene(truth, 300, false, 0.5, 0.1, 7);
  const auto a = ReconstructTwoView(TestK(), s.uv1, s.uv2);
  const auto b = ReconstructTwoView(TestK(), s.uv1, s.uv2);
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(a->cam2_from_cam1.rotation.coeffs(), b->cam2_from_cam1.rotation.coeffs());
  EXPECT_EQ(a->cam2_from_cam1.translation, b->cam2_from_cam1.translation);
  EXPECT_EQ(a->triangulated, b->triangulated);
  for (size_t i = 0; i < s.uv1.size(); ++i) EXPECT_EQ(a->p_in_cam1[i], b->p_in_cam1[i]);
}

TEST(Epipolar, HomographyAndFundamentalExact) {
  const Eigen::Matrix3d K = TestK();
  const Rigid3d truth = Motion(6.0, {0.2, 1.0, -0.1}, Eigen::Vector3d(-1.0, 0.2, 0.1));
  const Scene planar = MakeScene(truth, 50, true, 0.0, 0.0, 8);
  const Eigen::Matrix3d H = ComputeHomographyDlt(planar.uv1, planar.uv2);
  for (size_t i = 0; i < planar.uv1.size(); ++i) {
    EXPECT_LT(((H * planar.uv1[i].homogeneous()).hnormalized() - planar.uv2[i]).norm(), 1e-6);
  }
  const Scene general = MakeScene(truth, 50, false, 0.0, 0.0, 9);
  const NormalizedPoints n1 = NormalizePoints(general.uv1), n2 = NormalizePoints(general.uv2);
  const Eigen::Matrix3d F =
      n2.T.transpose() * ComputeFundamental8Point(n1.points, n2.points) * n1.T;
  std::vector<bool> inliers;
  ScoreFundamental(F, general.uv1, general.uv2, 1.0, &inliers);
  EXPECT_EQ(std::count(inliers.begin(), inliers.end(), true), 50);
  EXPECT_NEAR(F.determinant() / F.norm(), 0.0, 1e-12);
  // E decomposition contains the true rotation.
  Eigen::Matrix3d R1, R2;
  Eigen::Vector3d t;
  DecomposeEssential(K.transpose() * F * K, &R1, &R2, &t);
  const Eigen::Matrix3d R = truth.RotationMatrix();
  EXPECT_LT(std::min((R1 - R).norm(), (R2 - R).norm()), 1e-8);
  EXPECT_LT(std::min(DirErrDeg(t, truth.translation), DirErrDeg(-t, truth.translation)), 1e-6);
}

TEST(Epipolar, NormalizationHasZeroMeanUnitDeviation) {
  const std::vector<Eigen::Vector2d> p = {{1, 2}, {3, 8}, {10, -4}, {7, 5}};
  const NormalizedPoints n = NormalizePoints(p);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), dev = Eigen::Vector2d::Zero();
  for (const auto& q : n.points) mean += q / 4.0;
  for (const auto& q : n.points) dev += q.cwiseAbs() / 4.0;
  EXPECT_LT(mean.norm(), 1e-12);
  EXPECT_NEAR(dev.x(), 1.0, 1e-12);
  EXPECT_NEAR(dev.y(), 1.0, 1e-12);
  EXPECT_LT(((n.T * p[2].homogeneous()).head<2>() - n.points[2]).norm(), 1e-12);
}

}  // namespace
}  // namespace abslam
