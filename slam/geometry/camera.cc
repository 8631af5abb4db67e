#include "slam/geometry/camera.h"

#include <cmath>

namespace abslam {

bool PinholeCamera::HasDistortion() const {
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
