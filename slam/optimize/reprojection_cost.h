// Ceres pieces shared by pose optimisation and bundle adjustment: an SE(3) pose manifold and
// reprojection residuals with analytic Jacobians. A pose block is 7 doubles
// [qx qy qz qw tx ty tz] = cam_from_world; points are p_in_world (3 doubles); pixels undistorted.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slam/geometry/rigid3.h"

namespace abslam {

constexpr int kPoseAmbientSize = 7;
constexpr int kPoseTangentSize = 6;

// Writes / reads a pose block.
void PoseToBlock(const Rigid3d& cam_from_world, double* block);
Rigid3d PoseFromBlock(const double* block);

// Exp of so(3) as a unit quaternion (exact, with a small-angle branch).
Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& w);

// Left perturbation: Plus(T, [dt; dw]) = (Exp(dw) R, Exp(dw) t + dt), so that
// d(T * X)/d[dt; dw] at 0 = [I, -[T X]x]. Jacobians are "lifted": the cost functions put
// d residual / d tangent in the first six columns of their 7-column pose Jacobian (the last is
// zero) and PlusJacobian is [I6; 0]; Ceres only uses the product, which is then exact.
class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseAmbientSize; }
  int TangentSize() const override { return kPoseTangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

// Residual (project(cam_from_world * X) - uv) * sqrt_info for a fixed point X (pose only).
class PoseOnlyReprojectionCost : public ceres::SizedCostFunction<2, kPoseAmbientSize> {
 public:
  PoseOnlyReprojectionCost(double fx, double fy, double cx, double cy,
                           const Eigen::Vector3d& p_in_world, const Eigen::Vector2d& uv,
                           double sqrt_info)
      : fx_(fx),
        fy_(fy),
        cx_(cx),
        cy_(cy),
        p_in_world_(p_in_world),
        uv_(uv),
        sqrt_info_(sqrt_info) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double fx_, fy_, cx_, cy_;
  Eigen::Vector3d p_in_world_;
  Eigen::Vector2d uv_;
  double sqrt_info_;
};

// Residual (project(cam_from_world * p_in_world) - uv) * sqrt_info over a pose and a point.
class BaReprojectionCost : public ceres::SizedCostFunction<2, kPoseAmbientSize, 3> {
 public:
  BaReprojectionCost(double fx, double fy, double cx, double cy, const Eigen::Vector2d& uv,
                     double sqrt_info)
      : fx_(fx), fy_(fy), cx_(cx), cy_(cy), uv_(uv), sqrt_info_(sqrt_info) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double fx_, fy_, cx_, cy_;
  Eigen::Vector2d uv_;
  double sqrt_info_;
};

}  // namespace abslam
