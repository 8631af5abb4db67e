// Readers of the calibration files found in dataset folders (besides ORB-SLAM3 settings):
// EuRoC cam0/sensor.yaml, DSO/TUM-mono camera.txt and KITTI calib.txt (P0). Pixels, Hz.
#pragma once

#include <filesystem>
#include <optional>

#include "slam/geometry/camera.h"

namespace abslam {

struct SensorYaml {
  PinholeCamera camera;  // intrinsics [fu, fv, cu, cv], resolution, radial-tangential coefficients
  std::optional<double> rate_hz;
};

// Throws InputError naming the file and the key on a malformed or unsupported file.
SensorYaml ReadEurocSensorYaml(const std::filesystem::path& path);

// "[Pinhole|RadTan] fx fy cx cy [k1 k2 p1 p2 | 0]" then "width height" (DSO camera.txt). Relative
// intrinsics (cx, cy < 1) are scaled as DSO does: K = (w fx, h fy, w cx - 0.5, h cy - 0.5).
PinholeCamera ReadCameraTxt(const std::filesystem::path& path);

// fx fy cx cy from the 3x4 "P0:" matrix; size left at 0 (KITTI does not state it).
PinholeCamera ReadKittiCalib(const std::filesystem::path& path);

}  // namespace abslam
