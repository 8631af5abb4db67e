// Pinhole camera with optional distortion: radial-tangential (OpenCV plumb-bob) or equidistant
// (Kannala-Brandt).
// Pixel convention is OpenCV's: (0,0) is the centre of the top-left pixel, u right, v down.
// Camera optical frame: x right, y down, z forward.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

namespace abslam {

// How `dist` bends the rays: OpenCV's radial-tangential (plumb-bob; ORB-SLAM3 "PinHole") or the
// equidistant Kannala-Brandt model (OpenCV fisheye; ORB-SLAM3 "KannalaBrandt8").
enum class DistortionModel { kRadialTangential, kEquidistant };

// The equidistant model's theta_d(theta) = theta (1 + k1 theta^2 + .. + k4 theta^8) (k[0..3])
// and its derivative in theta.
double EquidistantThetaD(const std::array<double, 5>& k, double theta);
double EquidistantThetaDPrime(const std::array<double, 5>& k, double theta);

struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  DistortionModel model = DistortionModel::kRadialTangential;
  // Radial-tangential: k1, k2, p1, p2, k3 (all zero means no distortion). Equidistant: k1..k4
  // of theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8), theta the
  // ray's angle to the axis; the fifth is unused.
  std::array<double, 5> dist{0, 0, 0, 0, 0};

  // Equidistant counts as distorted even with zero coefficients (theta_d = theta is not a
  // pinhole).
  bool HasDistortion() const;
  Eigen::Matrix3d K() const;
  // Ideal (undistorted) projection of a point in the camera frame. Empty when z <= 0.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_in_cam) const;
  // Same without the depth check (z must be non-zero).
  Eigen::Vector2d ProjectUnchecked(const Eigen::Vector3d& p_in_cam) const {
    return {fx * p_in_cam.x() / p_in_cam.z() + cx, fy * p_in_cam.y() / p_in_cam.z() + cy};
  }
  // Ray (z = 1) through an undistorted pixel.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv) const {
    return {(uv.x() - cx) / fx, (uv.y() - cy) / fy, 1.0};
  }
  // Removes distortion from a measured pixel (iterative inverse); identity without distortion.
  // Equidistant: rays at 90 deg or more off the axis have no ideal pixel; they are clamped
  // just inside (89.4 deg).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& uv_distorted) const;
  // Applies distortion to an ideal pixel.
  Eigen::Vector2d Distort(const Eigen::Vector2d& uv_ideal) const;
  bool InImage(const Eigen::Vector2d& uv, double border = 0.0) const {
    return uv.x() >= border && uv.y() >= border && uv.x() <= width - 1 - border &&
           uv.y() <= height - 1 - border;
  }
  // fx = fy = width / (2 tan(hfov/2)), principal point at the image centre ((w-1)/2, (h-1)/2).
  static PinholeCamera FromHfov(int width, int height, double hfov_deg);
};

}  // namespace abslam
