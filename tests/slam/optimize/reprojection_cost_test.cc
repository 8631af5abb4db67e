// Analytic Jacobians of every residual against central differences through the manifold.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "slam/optimize/reprojection_cost.h"

namespace abslam {
namespace {

using Mat26 = Eigen::Matrix<double, 2, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;

Rigid3d TestPose() {
  return Rigid3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, -0.8, 0.5).normalized())),
      Eigen::Vector3d(0.2, -0.1, 0.7));
}

// J_tangent = J_ambient (2x7) * PlusJacobian (7x6).
Mat26 TangentJacobian(const Eigen::Matrix<double, 2, 7, Eigen::RowMajor>& J_ambient,
                      const double* pose) {
  PoseManifold m;
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
  m.PlusJacobian(pose, P.data());
  return J_ambient * P;
}

template <typename Residual>
Mat26 NumericPoseJacobian(const double* pose, Residual residual) {
  PoseManifold m;
  Mat26 J;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    double d[6] = {0, 0, 0, 0, 0, 0};
    double xp[7], xm[7];
    d[k] = h;
    m.Plus(pose, d, xp);
    d[k] = -h;
    m.Plus(pose, d, xm);
    J.col(k) = (residual(xp) - residual(xm)) / (2 * h);
  }
  return J;
}

double RelErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

TEST(ReprojectionCost, PoseOnlyJacobianMatchesCentralDifferences) {
  double pose[7];
  PoseToBlock(TestPose(), pose);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5, -0.3, 5.0), Eigen::Vector3d(-2.0, 1.5, 3.0),
                                   Eigen::Vector3d(0.1, 0.2, 12.0)}) {
    PoseOnlyReprojectionCost cost(500, 505, 319.5, 239.5, p, Eigen::Vector2d(300, 250), 1.0 / 1.2);
    auto residual = [&](const double* x) {
      Eigen::Vector2d r;
      const double* params[] = {x};
      cost.Evaluate(params, r.data(), nullptr);
      return r;
    };
    Eigen::Matrix<double, 2, 7, Eigen::RowMajor> J;
    double* jacobians[] = {J.data()};
    Eigen::Vector2d r;
    const double* params[] = {pose};
    ASSERT_TRUE(cost.Evaluate(params, r.data(), jacobians));
    EXPECT_LT(RelErr(TangentJacobian(J, pose), NumericPoseJacobian(pose, residual)), 1e-6);
  }
}

TEST(ReprojectionCost, BaJacobiansMatchCentralDifferences) {
  double pose[7];
  PoseToBlock(TestPose(), pose);
  BaReprojectionCost cost(480, 470, 320.0, 240.0, Eigen::Vector2d(310, 230), 0.7);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.5, -0.3, 5.0), Eigen::Vector3d(-2.0, 1.5, 3.0)}) {
    double point[3] = {p.x(), p.y(), p.z()};
    auto residual = [&](const double* x, const double* X) {
      Eigen::Vector2d r;
      const double* params[] = {x, X};
      cost.Evaluate(params, r.data(), nullptr);
      return r;
    };
    Eigen::Matrix<double, 2, 7, Eigen::RowMajor> Jpose;
    Eigen::Matrix<double, 2, 3, Eigen::RowMajor> Jpoint;
    double* jacobians[] = {Jpose.data(), Jpoint.data()};
    Eigen::Vector2d r;
    const double* params[] = {pose, point};
    ASSERT_TRUE(cost.Evaluate(params, r.data(), jacobians));
    const Mat26 num_pose =
        NumericPoseJacobian(pose, [&](const double* x) { return residual(x, point); });
    EXPECT_LT(RelErr(TangentJacobian(Jpose, pose), num_pose), 1e-6);
    Mat23 num_point;
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      double xp[3] = {point[0], point[1], point[2]}, xm[3] = {point[0], point[1], point[2]};
      xp[k] += h;
      xm[k] -= h;
      num_point.col(k) = (residual(pose, xp) - residual(pose, xm)) / (2 * h);
    }
    EXPECT_LT(RelErr(Jpoint, num_point), 1e-6);
    // Residual value itself.
    const Eigen::Vector3d pc = TestPose() * p;
    const Eigen::Vector2d expected =
        (Eigen::Vector2d(480 * pc.x() / pc.z() + 320, 470 * pc.y() / pc.z() + 240) -
         Eigen::Vector2d(310, 230)) *
        0.7;
    EXPECT_LT((r - expected).norm(), 1e-9);
  }
}

TEST(PoseManifold, PlusMinusRoundTripAndLeftPerturbation) {
  PoseManifold m;
  double x[7];
  PoseToBlock(TestPose(), x);
  const double delta[6] = {0.01, -0.02, 0.03, 0.05, -0.04, 0.02};
  double y[7], back[6];
  ASSERT_TRUE(m.Plus(x, delta, y));
  ASSERT_TRUE(m.Minus(y, x, back));
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(back[k], delta[k], 1e-12);
  // Plus is T' = Exp(dw) T with translation offset dt.
  const Rigid3d T = PoseFromBlock(x), Ty = PoseFromBlock(y);
  const Eigen::Quaterniond dq = QuaternionExp(Eigen::Vector3d(delta[3], delta[4], delta[5]));
  EXPECT_LT(RotationAngle(Ty.rotation * (dq * T.rotation).conjugate()), 1e-12);
  EXPECT_LT((Ty.translation - (dq * T.translation + Eigen::Vector3d(delta[0], delta[1], delta[2])))
                .norm(),
            1e-12);
  EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(y).norm(), 1.0, 1e-14);
}

}  // namespace
}  // namespace abslam
