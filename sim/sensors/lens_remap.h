// Lens distortion rendered exactly: the renderer draws a wider pinhole view (render_camera())
// that holds every ray the distorted image sees, and Apply looks each output pixel's ray up in
// it (bilinear). The ground truth pose is unchanged: a point projects through LensModel::Project
// to where the remapped image shows it.
#pragma once

#include <opencv2/core.hpp>

#include "sim/sensors/lens_model.h"
#include "slam/geometry/camera.h"

namespace abslam::sim {

// The lowest scale `auto` chooses: a wide lens (a fisheye) would need less to keep the output's
// pixel count, but then its image centre is interpolated from under 0.6 render pixels per
// output pixel, and the SLAM loses frames there (docs/camera.md, "Distorted sequences").
constexpr double kAutoRenderScaleMin = 0.6;

struct LensRemapOptions {
  // Focal length of the wide render over the output's (1 = the same pixel size at the image
  // centre; a barrel lens compresses the edges, so they are oversampled anyway). 0 = auto: the
  // scale at which the render has as many pixels as the output, within
  // [kAutoRenderScaleMin, 1]. An explicit scale may be as low as 0.5.
  double render_scale = 0.0;
  int margin_px = 2;  // around the outermost ray, so bilinear lookups stay inside
  void Check() const;
};

class LensRemap {
 public:
  // InputError naming camera.distortion when the lens fails LensModel::Check.
  LensRemap(const LensModel& lens, const LensRemapOptions& options);
  // The pinhole view to render: centred principal point, focal render_scale * (fx, fy).
  const PinholeCamera& render_camera() const { return render_camera_; }
  const LensModel& lens() const { return lens_; }
  // Wide render (render_camera() size, CV_32FC1 or CV_8UC1) -> output image (lens size).
  // interpolation: cv::INTER_LINEAR (images) or cv::INTER_NEAREST (depth).
  cv::Mat Apply(const cv::Mat& render, int interpolation = 1) const;
  // Bilinear, into *out (reallocated only when its size or type differs), through the
  // fixed-point maps (1/32 px) built once: no per-frame conversion of the maps.
  void Apply(const cv::Mat& render, cv::Mat* out) const;
  // The focal scale the render uses (render_scale, or the auto one).
  double render_scale() const { return render_camera_.fx / lens_.intrinsics.fx; }

 private:
  LensModel lens_;
  PinholeCamera render_camera_;
  cv::Mat map_x_, map_y_;      // CV_32F, output size: source pixel of each output pixel
  cv::Mat map_xy_, map_frac_;  // the same as cv::convertMaps' CV_16SC2 + CV_16UC1 pair
};

}  // namespace abslam::sim
