#include "slam/solve/triangulation.h"

#include <Eigen/Dense>
#include <cmath>

namespace abslam {

std::optional<Eigen::Vector3d> TriangulateDlt(const Eigen::Matrix<double, 3, 4>& P1,
                                              const Eigen::Matrix<double, 3, 4>& P2,
                                              const Eigen::Vector2d& uv1,
                                              const Eigen::Vector2d& uv2) {
  Eigen::Matrix4d A;
  A.row(0) = uv1.x() * P1.row(2) - P1.row(0);
  A.row(1) = uv1.y() * P1.row(2) - P1.row(1);
  A.row(2) = uv2.x() * P2.row(2) - P2.row(0);
  A.row(3) = uv2.y() * P2.row(2) - P2.row(1);
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d sv = svd.singularValues();
  // The null space must be one-dimensional: rank 3.
  if (!(sv(0) > 0) || !(sv(2) > 1e-12 * sv(0))) return std::nullopt;
  const Eigen::Vector4d x = svd.matrixV().col(3);
  if (!(std::abs(x(3)) > 1e-12 * x.head<3>().norm())) return std::nullopt;
  const Eigen::Vector3d p = x.head<3>() / x(3);
  if (!p.allFinite()) return std::nullopt;
  return p;
}

}  // namespace abslam
