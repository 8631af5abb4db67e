// `abslam shake`: an exact shaken copy of a recorded sequence with ground truth. Each frame is
// re-rendered as seen by a camera rotating about its optical centre (homography K' R K^-1),
// with exposure blur as the average of sub-frame warps, a margin crop so that no warp edge
// shows (calibration adjusted), and ground truth world_from_shaken = world_from_cam *
// cam_from_shaken. Pixels, seconds, degrees. Output keeps the input's layout (KITTI, EuRoC/own,
// TUM).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/shake/vibration.h"
#include "slam/geometry/camera.h"

namespace abslam {

struct ShakeOptions {
  VibrationOptions vibration;
  double exposure_ms = 10.0;  // shutter open time of the shaken camera; 0 = one warp per frame
  int subframes = 0;          // warps averaged per frame; 0 = 1 + ceil(exposure_ms), at most 21
  void Check() const;         // throws InputError
  int SubframeCount() const;
};

struct ShakeSummary {
  std::string layout;  // "kitti" | "euroc" | "tum"
  int frames = 0;
  int margin_x = 0, margin_y = 0;  // pixels cropped on each side
  PinholeCamera camera_out;        // calibration of the written images
  double peak_pitch_deg = 0.0, peak_yaw_deg = 0.0, peak_roll_deg = 0.0;  // at frame times
};

// Pixel map from the input image to the shaken, cropped image: K_out * shaken_from_cam * K_in^-1.
Eigen::Matrix3d RotationHomography(const PinholeCamera& in, const PinholeCamera& out,
                                   const Eigen::Matrix3d& cam_from_shaken);

// Smallest symmetric margins (x, y) such that every warp samples inside the input image.
// Throws InputError when the rotations are too large for any crop.
std::pair<int, int> CropMargins(const PinholeCamera& in,
                                const std::vector<Eigen::Matrix3d>& cam_from_shaken);

// `in` cropped by the margins: size minus twice the margin, principal point shifted.
PinholeCamera CroppedCamera(const PinholeCamera& in, int margin_x, int margin_y);

// Average of the warps of `image` under each rotation (8-bit output, same channels).
cv::Mat RenderShaken(const cv::Mat& image, const PinholeCamera& in, const PinholeCamera& out,
                     const std::vector<Eigen::Matrix3d>& cam_from_shaken);

// Reads `in_dir` (any layout OpenSequence reads, with groundtruth.txt), writes the shaken copy to
// `out_dir` atomically (temporary sibling, renamed when complete). Throws InputError on bad input.
ShakeSummary ShakeSequence(const std::filesystem::path& in_dir,
                           const std::filesystem::path& out_dir, const ShakeOptions& options);

}  // namespace abslam
