#include "slam/optimize/reprojection_cost.h"

#include <cmath>

namespace abslam {

void PoseToBlock(const Rigid3d& cam_from_world, double* block) {
  const Eigen::Quaterniond q = cam_from_world.rotation.normalized();
  block[0] = q.x();
  block[1] = q.y();
  block[2] = q.z();
  block[3] = q.w();
  block[4] = cam_from_world.translation.x();
  block[5] = cam_from_world.translation.y();
  block[6] = cam_from_world.translation.z();
}

Rigid3d PoseFromBlock(const double* block) {
  return Rigid3d(Eigen::Quaterniond(block[3], block[0], block[1], block[2]),
                 Eigen::Vector3d(block[4], block[5], block[6]));
}

Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  if (theta2 < 1e-16) {
    return Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  }
  const double theta = std::sqrt(theta2);
  const double s = std::sin(0.5 * theta) / theta;
  return Eigen::Quaterniond(std::cos(0.5 * theta), s * w.x(), s * w.y(), s * w.z());
}

namespace {

Eigen::Vector3d QuaternionLog(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  if (n < 1e-12) return 2.0 * v;
  return 2.0 * std::atan2(n, q.w()) * v / n;
}

// d(project(p))/dp for the pinhole model.
inline Eigen::Matrix<double, 2, 3> ProjectionJacobian(double fx, double fy,
                                                      const Eigen::Vector3d& p) {
  const double iz = 1.0 / p.z();
  const double iz2 = iz * iz;
  Eigen::Matrix<double, 2, 3> J;
  J << fx * iz, 0.0, -fx * p.x() * iz2, 0.0, fy * iz, -fy * p.y() * iz2;
  return J;
}

// Keeps the division finite for points on the camera plane; the chi2 test then rejects them.
inline Eigen::Vector3d SafeDepth(Eigen::Vector3d p) {
  if (std::abs(p.z()) < 1e-9) p.z() = p.z() < 0 ? -1e-9 : 1e-9;
  return p;
}

// Fills the lifted 2x7 pose Jacobian: [dr/dt, dr/dw, 0].
inline void FillPoseJacobian(const Eigen::Matrix<double, 2, 3>& Jp, const Eigen::Vector3d& p_cam,
                             double* out) {
  Eigen::Map<Eigen::Matrix<double, 2, kPoseAmbientSize, Eigen::RowMajor>> J(out);
  J.leftCols<3>() = Jp;
  J.block<2, 3>(0, 3) = -Jp * Skew(p_cam);
  J.col(6).setZero();
}

}  // namespace

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  const Eigen::Map<const Eigen::Vector3d> t(x + 4);
  const Eigen::Map<const Eigen::Vector3d> dt(delta);
  const Eigen::Map<const Eigen::Vector3d> dw(delta + 3);
  const Eigen::Quaterniond dq = QuaternionExp(dw);
  Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta);
  Eigen::Map<Eigen::Vector3d> t_out(x_plus_delta + 4);
  const Eigen::Vector3d t_new = dq * t + dt;
  q_out = (dq * q).normalized();
  t_out = t_new;
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, kPoseAmbientSize, kPoseTangentSize, Eigen::RowMajor>> J(
      jacobian);
  J.setZero();
  J.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Quaterniond> qy(y), qx(x);
  const Eigen::Map<const Eigen::Vector3d> ty(y + 4), tx(x + 4);
  const Eigen::Vector3d dw = QuaternionLog(qy * qx.conjugate());
  const Eigen::Vector3d dt = ty - QuaternionExp(dw) * tx;
  Eigen::Map<Eigen::Matrix<double, 6, 1>> out(y_minus_x);
  out.head<3>() = dt;
  out.tail<3>() = dw;
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, kPoseTangentSize, kPoseAmbientSize, Eigen::RowMajor>> J(
      jacobian);
  J.setZero();
  J.leftCols<6>().setIdentity();
  return true;
}

bool PoseOnlyReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                        double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> t(parameters[0] + 4);
  const Eigen::Vector3d p_cam = SafeDepth(q * p_in_world_ + t);
  const double iz = 1.0 / p_cam.z();
  residuals[0] = (fx_ * p_cam.x() * iz + cx_ - uv_.x()) * sqrt_info_;
  residuals[1] = (fy_ * p_cam.y() * iz + cy_ - uv_.y()) * sqrt_info_;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    const Eigen::Matrix<double, 2, 3> Jp = ProjectionJacobian(fx_, fy_, p_cam) * sqrt_info_;
    FillPoseJacobian(Jp, p_cam, jacobians[0]);
  }
  return true;
}

bool BaReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> t(parameters[0] + 4);
  const Eigen::Map<const Eigen::Vector3d> p_world(parameters[1]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d p_cam = SafeDepth(R * p_world + t);
  const double iz = 1.0 / p_cam.z();
  residuals[0] = (fx_ * p_cam.x() * iz + cx_ - uv_.x()) * sqrt_info_;
  residuals[1] = (fy_ * p_cam.y() * iz + cy_ - uv_.y()) * sqrt_info_;
  if (jacobians != nullptr) {
    const Eigen::Matrix<double, 2, 3> Jp = ProjectionJacobian(fx_, fy_, p_cam) * sqrt_info_;
    if (jacobians[0] != nullptr) FillPoseJacobian(Jp, p_cam, jacobians[0]);
    if (jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> Jx(jacobians[1]);
      Jx = Jp * R;
    }
  }
  return true;
}

}  // namespace abslam
