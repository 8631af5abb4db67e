// Umeyama's closed-form point-set alignment (point_alignment.h).
#include "slam/geometry/point_alignment.h"

#include <Eigen/SVD>
#include <limits>

#include "slam/util/error.h"

namespace abslam {

PointAlignment AlignPoints(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target, AlignScale scale) {
  Require(source.size() == target.size() && !source.empty(),
          "point alignment needs equally many source and target points (at least 1)");
  const double n = static_cast<double>(source.size());
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_y = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    mean_x += source[i];
    mean_y += target[i];
  }
  mean_x /= n;
  mean_y /= n;
  double sigma_x = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3d dx = source[i] - mean_x;
    sigma_x += dx.squaredNorm();
    cov += (target[i] - mean_y) * dx.transpose();
  }
  sigma_x /= n;
  cov /= n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  PointAlignment result;
  int rank = 0;
  for (int k = 0; k < 3; ++k) rank += d[k] > std::numeric_limits<double>::epsilon() ? 1 : 0;
  result.degenerate = rank < 2;
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (u.determinant() * v.determinant() < 0.0) s(2, 2) = -1.0;
  const Eigen::Matrix3d r = u * s * v.transpose();
  double c = 1.0;
  if (scale == AlignScale::kUmeyama) {
    Require(sigma_x > 0.0, "Sim(3) alignment impossible: all source points coincide");
    c = (d.asDiagonal() * s).trace() / sigma_x;
  } else if (scale == AlignScale::kHorn) {
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < source.size(); ++i) {
      const Eigen::Vector3d rx = r * (source[i] - mean_x);
      num += (target[i] - mean_y).dot(rx);
      den += rx.squaredNorm();
    }
    c = den > 0 ? num / den : 1.0;
  }
  result.target_from_source = Sim3d(c, Eigen::Quaterniond(r), mean_y - c * (r * mean_x));
  return result;
}

}  // namespace abslam
