// Triangulation of one point from two views (used by the two-view start and by local mapping).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace abslam {

// Linear (DLT) triangulation of one point from two 3x4 projection matrices P = K [R|t]
// (cam_from_world) and pixel observations. Empty when the system is degenerate.
std::optional<Eigen::Vector3d> TriangulateDlt(const Eigen::Matrix<double, 3, 4>& P1,
                                              const Eigen::Matrix<double, 3, 4>& P2,
                                              const Eigen::Vector2d& uv1,
                                              const Eigen::Vector2d& uv2);

}  // namespace abslam
