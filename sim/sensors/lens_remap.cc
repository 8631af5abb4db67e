// Wide pinhole render -> distorted output, through per-pixel maps built once.
#include "sim/sensors/lens_remap.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "slam/util/error.h"

namespace abslam::sim {

void LensRemapOptions::Check() const {
  Require(render_scale == 0.0 || (render_scale >= 0.5 && render_scale <= 4.0),
          "camera.distortion.render_scale: expected auto or a number in [0.5, 4]");
  Require(margin_px >= 1 && margin_px <= 64, "LensRemapOptions.margin_px: expected 1..64");
}

LensRemap::LensRemap(const LensModel& lens, const LensRemapOptions& options) : lens_(lens) {
  options.Check();
  lens.Check("camera.distortion");
  const int w = lens.intrinsics.width, h = lens.intrinsics.height;
  // Undistorted normalised coordinates of every output pixel's ray.
  cv::Mat nx(h, w, CV_64F), ny(h, w, CV_64F);
  double max_x = 0.0, max_y = 0.0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::optional<Eigen::Vector3d> ray = lens.Unproject(Eigen::Vector2d(u, v));
      Require(ray.has_value() && ray->z() > 0.0,
              "camera.distortion: expected a ray in front of the camera for every pixel");
      const double x = ray->x() / ray->z(), y = ray->y() / ray->z();
      nx.at<double>(v, u) = x;
      ny.at<double>(v, u) = y;
      max_x = std::max(max_x, std::abs(x));
      max_y = std::max(max_y, std::abs(y));
    }
  }
  double scale = options.render_scale;
  if (scale == 0.0) {
    // Auto: the rays' extent at the output's focal length, shrunk to the output's pixel count
    // (1 for a lens that does not widen the view; at least kAutoRenderScaleMin).
    const double extent_px2 = 4.0 * max_x * lens.intrinsics.fx * max_y * lens.intrinsics.fy;
    scale = std::clamp(std::sqrt(double(w) * h / extent_px2), kAutoRenderScaleMin, 1.0);
  }
  // Centred principal point; the size keeps the output's parity, so that at render_scale 1 an
  // undistorted output pixel falls exactly on a render pixel.
  auto extent = [&](int size, double half_extent) {
    const int base = int(std::lround(scale * size));
    const int pad = std::max(0, int(std::ceil(half_extent - 0.5 * (base - 1))));
    return base + 2 * pad;
  };
  PinholeCamera& rc = render_camera_;
  rc.fx = scale * lens.intrinsics.fx;
  rc.fy = scale * lens.intrinsics.fy;
  rc.width = extent(w, max_x * rc.fx + options.margin_px);
  rc.height = extent(h, max_y * rc.fy + options.margin_px);
  rc.cx = 0.5 * (rc.width - 1);
  rc.cy = 0.5 * (rc.height - 1);
  map_x_.create(h, w, CV_32F);
  map_y_.create(h, w, CV_32F);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      map_x_.at<float>(v, u) = float(rc.fx * nx.at<double>(v, u) + rc.cx);
      map_y_.at<float>(v, u) = float(rc.fy * ny.at<double>(v, u) + rc.cy);
    }
  }
  cv::convertMaps(map_x_, map_y_, map_xy_, map_frac_, CV_16SC2);
}

void LensRemap::Apply(const cv::Mat& render, cv::Mat* out) const {
  Require(render.cols == render_camera_.width && render.rows == render_camera_.height,
          "LensRemap::Apply: expected an image of the render camera's size");
  cv::remap(render, *out, map_xy_, map_frac_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

cv::Mat LensRemap::Apply(const cv::Mat& render, int interpolation) const {
  Require(render.cols == render_camera_.width && render.rows == render_camera_.height,
          "LensRemap::Apply: expected an image of the render camera's size");
  cv::Mat out;
  cv::remap(render, out, map_x_, map_y_, interpolation, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace abslam::sim
