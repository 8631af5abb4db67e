// Lens models: forward distortion in closed form, inverse by Newton iterations, and the fold-over
// check of the coefficients over the image.
#include "sim/sensors/lens_model.h"

#include <Eigen/Dense>
#include <cmath>

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

constexpr double kMaxRayAngleRad = 80.0 * M_PI / 180.0;

// Radial factor of radtan at r^2; theta_d of equidistant is the SLAM camera's
// (slam/geometry/camera.h).
double RadialFactor(const std::array<double, 5>& k, double r2) {
  return 1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
}
double ThetaD(const std::array<double, 5>& k, double th) { return EquidistantThetaD(k, th); }
double ThetaDPrime(const std::array<double, 5>& k, double th) {
  return EquidistantThetaDPrime(k, th);
}

Eigen::Vector2d RadTan(const std::array<double, 5>& k, double x, double y) {
  const double r2 = x * x + y * y, radial = RadialFactor(k, r2);
  return {x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x),
          y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y};
}

Eigen::Matrix2d RadTanJacobian(const std::array<double, 5>& k, double x, double y) {
  const double r2 = x * x + y * y, radial = RadialFactor(k, r2);
  const double d_radial_dr2 = k[0] + r2 * (2 * k[1] + 3 * r2 * k[4]);
  Eigen::Matrix2d j;
  j(0, 0) = radial + x * d_radial_dr2 * 2 * x + 2 * k[2] * y + k[3] * 6 * x;
  j(0, 1) = x * d_radial_dr2 * 2 * y + 2 * k[2] * x + k[3] * 2 * y;
  j(1, 0) = y * d_radial_dr2 * 2 * x + k[2] * 2 * x + 2 * k[3] * y;
  j(1, 1) = radial + y * d_radial_dr2 * 2 * y + k[2] * 6 * y + 2 * k[3] * x;
  return j;
}

}  // namespace

LensModel LensModel::FromPinhole(const PinholeCamera& p, LensType type,
                                 const std::array<double, 5>& coeffs) {
  LensModel m;
  m.type = type;
  m.intrinsics = p;
  m.intrinsics.dist = {0, 0, 0, 0, 0};
  m.coeffs = type == LensType::kPinhole ? std::array<double, 5>{0, 0, 0, 0, 0} : coeffs;
  if (type == LensType::kEquidistant) m.coeffs[4] = 0.0;
  return m;
}

bool LensModel::HasDistortion() const {
  if (type == LensType::kEquidistant) return true;  // equidistant differs from a pinhole anyway
  for (double c : coeffs)
    if (c != 0.0) return true;
  return false;
}

Eigen::Vector2d LensModel::DistortNormalized(const Eigen::Vector3d& ray) const {
  if (type == LensType::kEquidistant) {
    const double r = std::hypot(ray.x(), ray.y());
    if (r < 1e-15) return {0.0, 0.0};
    const double th = std::atan2(r, ray.z());
    const double s = ThetaD(coeffs, th) / r;
    return {ray.x() * s, ray.y() * s};
  }
  const double x = ray.x() / ray.z(), y = ray.y() / ray.z();
  if (type == LensType::kPinhole) return {x, y};
  return RadTan(coeffs, x, y);
}

std::optional<Eigen::Vector2d> LensModel::Project(const Eigen::Vector3d& p) const {
  if (type == LensType::kEquidistant) {
    if (std::atan2(std::hypot(p.x(), p.y()), p.z()) >= 0.5 * M_PI) return std::nullopt;
  } else if (p.z() <= 0.0) {
    return std::nullopt;
  }
  const Eigen::Vector2d d = DistortNormalized(p);
  return intrinsics.ProjectUnchecked(Eigen::Vector3d(d.x(), d.y(), 1.0));
}

std::optional<Eigen::Vector3d> LensModel::Unproject(const Eigen::Vector2d& uv) const {
  const Eigen::Vector3d n = intrinsics.Unproject(uv);
  const double xd = n.x(), yd = n.y();
  if (type == LensType::kPinhole) return Eigen::Vector3d(xd, yd, 1.0).normalized();
  if (type == LensType::kEquidistant) {
    const double td = std::hypot(xd, yd);
    if (td < 1e-15) return Eigen::Vector3d(0, 0, 1);
    double th = std::min(td, 0.5 * M_PI);
    for (int i = 0; i < 50; ++i) {
      const double step = (ThetaD(coeffs, th) - td) / ThetaDPrime(coeffs, th);
      th -= step;
      if (std::abs(step) < 1e-14) break;
    }
    if (!(std::abs(ThetaD(coeffs, th) - td) < 1e-9) || th < 0.0 || th >= 0.5 * M_PI)
      return std::nullopt;
    const double s = std::sin(th) / td;
    return Eigen::Vector3d(xd * s, yd * s, std::cos(th));
  }
  Eigen::Vector2d x(xd, yd);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d f = RadTan(coeffs, x.x(), x.y()) - Eigen::Vector2d(xd, yd);
    if (f.norm() < 1e-13) break;
    x -= RadTanJacobian(coeffs, x.x(), x.y()).inverse() * f;
    if (!x.allFinite()) return std::nullopt;
  }
  if (!((RadTan(coeffs, x.x(), x.y()) - Eigen::Vector2d(xd, yd)).norm() < 1e-9))
    return std::nullopt;
  return Eigen::Vector3d(x.x(), x.y(), 1.0).normalized();
}

void LensModel::Check(const std::string& key) const {
  if (type == LensType::kPinhole) return;
  // Farthest image corner in distorted normalised coordinates.
  double corner = 0.0;
  for (double u : {-0.5, intrinsics.width - 0.5})
    for (double v : {-0.5, intrinsics.height - 0.5}) {
      const Eigen::Vector3d n = intrinsics.Unproject(Eigen::Vector2d(u, v));
      corner = std::max(corner, std::hypot(n.x(), n.y()));
    }
  // Walk the undistorted radius (equidistant: the ray angle) out until the distorted radius
  // passes the corner; it must grow all the way.
  const double limit = type == LensType::kEquidistant ? kMaxRayAngleRad : std::tan(kMaxRayAngleRad);
  const int steps = 20000;
  double prev = 0.0;
  bool reached = false;
  for (int i = 1; i <= steps; ++i) {
    const double r = limit * i / steps;
    const double rd =
        type == LensType::kEquidistant ? ThetaD(coeffs, r) : r * RadialFactor(coeffs, r * r);
    if (rd <= prev) {
      throw InputError(key +
                       ": expected coefficients whose distortion is monotonic inside the "
                       "image (the distorted radius stops growing at " +
                       std::to_string(prev) + " of the " + std::to_string(corner) +
                       " needed to reach the image corner)");
    }
    prev = rd;
    if (rd >= corner) {
      reached = true;
      break;
    }
  }
  if (!reached) {
    throw InputError(key +
                     ": expected a lens whose image corners are less than 80 deg off the "
                     "optical axis (the distortion and camera.hfov_deg need more)");
  }
  // Border pixels must unproject (tangential terms can fold the image too) and stay monotonic
  // along the border.
  for (int side = 0; side < 4; ++side) {
    const int n = side < 2 ? intrinsics.width : intrinsics.height;
    for (int i = 0; i < n; i += 4) {
      const Eigen::Vector2d uv = side == 0   ? Eigen::Vector2d(i, 0)
                                 : side == 1 ? Eigen::Vector2d(i, intrinsics.height - 1)
                                 : side == 2 ? Eigen::Vector2d(0, i)
                                             : Eigen::Vector2d(intrinsics.width - 1, i);
      const std::optional<Eigen::Vector3d> ray = Unproject(uv);
      if (!ray || std::acos(std::clamp(ray->z(), -1.0, 1.0)) >= kMaxRayAngleRad) {
        throw InputError(key +
                         ": expected coefficients that map every image pixel to one ray "
                         "(pixel (" +
                         std::to_string(int(uv.x())) + ", " + std::to_string(int(uv.y())) +
                         ") has none within 80 deg of the axis)");
      }
      if (type == LensType::kRadialTangential) {
        const Eigen::Vector2d x(ray->x() / ray->z(), ray->y() / ray->z());
        if (RadTanJacobian(coeffs, x.x(), x.y()).determinant() <= 0.0) {
          throw InputError(key +
                           ": expected coefficients whose distortion does not fold over "
                           "inside the image");
        }
      }
    }
  }
}

PinholeCamera LensModel::ToSlamCamera() const {
  PinholeCamera p = intrinsics;
  if (type == LensType::kRadialTangential) p.dist = coeffs;
  if (type == LensType::kEquidistant) {
    p.model = DistortionModel::kEquidistant;
    p.dist = coeffs;
  }
  return p;
}

}  // namespace abslam::sim
