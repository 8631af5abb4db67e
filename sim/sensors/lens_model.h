// Lens models of the rendered camera: pinhole, radial-tangential (OpenCV plumb-bob: k1, k2, p1,
// p2, k3) and equidistant (Kannala-Brandt / OpenCV fisheye: k1..k4). Project maps a point in
// the camera optical frame (x right, y down, z forward) to the distorted pixel the image shows;
// Unproject is its inverse (Newton iterations). Pixels as in slam/geometry/camera.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "sim/scenario/camera_options.h"
#include "slam/geometry/camera.h"

namespace abslam::sim {

struct LensModel {
  LensType type = LensType::kPinhole;
  PinholeCamera intrinsics;  // size, focal lengths, principal point; its dist stays zero
  // radtan: k1, k2, p1, p2, k3; equidistant: k1, k2, k3, k4 (the fifth is unused).
  std::array<double, 5> coeffs{0, 0, 0, 0, 0};

  // Pinhole intrinsics (fx from the horizontal field of view as PinholeCamera::FromHfov).
  static LensModel FromPinhole(const PinholeCamera& pinhole, LensType type,
                               const std::array<double, 5>& coeffs);

  bool HasDistortion() const;
  // Distorted pixel of a camera-frame point; empty behind the camera (radtan, pinhole: z <= 0;
  // equidistant: angle to the axis >= 90 deg).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_in_cam) const;
  // Distorted normalised coordinates of the undistorted (x/z, y/z) point (radtan, pinhole), or
  // of the ray's direction for equidistant.
  Eigen::Vector2d DistortNormalized(const Eigen::Vector3d& ray) const;
  // Ray (unit length) through a distorted pixel; empty when the iteration does not converge.
  std::optional<Eigen::Vector3d> Unproject(const Eigen::Vector2d& uv) const;
  // Throws InputError naming `key` when the model folds over inside the image: the distorted
  // radius must grow with the undistorted one (angle for equidistant) out to the farthest
  // image corner, and every border pixel must unproject (to less than 80 deg off the axis:
  // the remap renders a pinhole view). `key` is the scenario key of the coefficients.
  void Check(const std::string& key) const;
  // The SLAM's camera of the same lens (slam/geometry/camera.h carries both distortion
  // models): what the SLAM reads from the sequence's calib.yaml.
  PinholeCamera ToSlamCamera() const;
};

}  // namespace abslam::sim
