#include "slam/geometry/camera.h"

#include <algorithm>
#include <cmath>

namespace abslam {

namespace {

// Largest ray angle an undistorted (ideal) pixel stands for: tan grows without bound at 90 deg.
constexpr double kMaxTheta = 0.99 * M_PI / 2;

}  // namespace

double EquidistantThetaD(const std::array<double, 5>& k, double th) {
  const double t2 = th * th;
  return th * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

double EquidistantThetaDPrime(const std::array<double, 5>& k, double th) {
  const double t2 = th * th;
  return 1.0 + t2 * (3 * k[0] + t2 * (5 * k[1] + t2 * (7 * k[2] + t2 * 9 * k[3])));
}

bool PinholeCamera::HasDistortion() const {
  if (model == DistortionModel::kEquidistant) return true;
  for (double d : dist) {
    if (d != 0.0) return true;
  }
  return false;
}

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

std::optional<Eigen::Vector2d> PinholeCamera::Project(const Eigen::Vector3d& p_in_cam) const {
  if (p_in_cam.z() <= 1e-9) return std::nullopt;
  return ProjectUnchecked(p_in_cam);
}

Eigen::Vector2d PinholeCamera::Distort(const Eigen::Vector2d& uv_ideal) const {
  if (!HasDistortion()) return uv_ideal;
  const double x = (uv_ideal.x() - cx) / fx;
  const double y = (uv_ideal.y() - cy) / fy;
  if (model == DistortionModel::kEquidistant) {
    const double r = std::hypot(x, y);
    if (r < 1e-15) return uv_ideal;
    const double s = EquidistantThetaD(dist, std::atan(r)) / r;
    return {fx * x * s + cx, fy * y * s + cy};
  }
  const double r2 = x * x + y * y;
  const double radial = 1 + dist[0] * r2 + dist[1] * r2 * r2 + dist[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * dist[2] * x * y + dist[3] * (r2 + 2 * x * x);
  const double yd = y * radial + dist[2] * (r2 + 2 * y * y) + 2 * dist[3] * x * y;
  return {fx * xd + cx, fy * yd + cy};
}

Eigen::Vector2d PinholeCamera::Undistort(const Eigen::Vector2d& uv_distorted) const {
  if (!HasDistortion()) return uv_distorted;
  // Fixed-point iteration as in cv::undistortPoints, then a few Gauss-Newton-free refinements.
  const double xd = (uv_distorted.x() - cx) / fx;
  const double yd = (uv_distorted.y() - cy) / fy;
  if (model == DistortionModel::kEquidistant) {
    // Newton on theta_d(theta) = |(xd, yd)|, from theta = theta_d.
    const double td = std::hypot(xd, yd);
    if (td < 1e-15) return uv_distorted;
    double th = std::min(td, kMaxTheta);
    for (int i = 0; i < 20; ++i) {
      const double step = (EquidistantThetaD(dist, th) - td) / EquidistantThetaDPrime(dist, th);
      th = std::clamp(th - step, 0.0, kMaxTheta);
      if (std::abs(step) < 1e-12) break;
    }
    const double s = std::tan(th) / td;
    return {fx * xd * s + cx, fy * yd * s + cy};
  }
  double x = xd, y = yd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1 + dist[0] * r2 + dist[1] * r2 * r2 + dist[4] * r2 * r2 * r2;
    const double dx = 2 * dist[2] * x * y + dist[3] * (r2 + 2 * x * x);
    const double dy = dist[2] * (r2 + 2 * y * y) + 2 * dist[3] * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
  return {fx * x + cx, fy * y + cy};
}

PinholeCamera PinholeCamera::FromHfov(int width, int height, double hfov_deg) {
  PinholeCamera cam;
  cam.width = width;
  cam.height = height;
  const double f = width / (2.0 * std::tan(hfov_deg * M_PI / 360.0));
  cam.fx = cam.fy = f;
  cam.cx = (width - 1) / 2.0;
  cam.cy = (height - 1) / 2.0;
  return cam;
}

}  // namespace abslam
