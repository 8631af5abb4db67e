// Camera model orchestration and the presets.
#include "sim/sensors/camera_model.h"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

CameraModel::CameraModel(const CameraModelOptions& options, const PinholeCamera& output,
                         double initial_exposure_ms, uint64_t seed)
    : options_(options),
      lens_(LensModel::FromPinhole(output, options.lens, options.distortion)),
      render_camera_(output),
      chain_(options.photometric, output.width, output.height, output.cx, output.cy),
      auto_exposure_(options.auto_exposure, {initial_exposure_ms, options.gain},
                     options.photometric.response),
      seed_(seed) {
  options.Check();
  if (lens_.type != LensType::kPinhole) {
    LensRemapOptions remap;
    remap.render_scale = options.render_scale;
    remap_ = std::make_unique<LensRemap>(lens_, remap);
    render_camera_ = remap_->render_camera();
  }
  // The renderer's 8-bit encoding is sRGB; its inverse gives the linear radiance back.
  linear_lut_.resize(256);
  for (int i = 0; i < 256; ++i) {
    const double v = i / 255.0;
    linear_lut_[size_t(i)] = float(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
  }
}

cv::Mat CameraModel::RemapDepth(const cv::Mat& depth) const {
  return remap_ ? remap_->Apply(depth, cv::INTER_NEAREST) : depth;
}

void CameraModel::Linearise(const cv::Mat& render8, cv::Mat* linear) const {
  linear->create(render8.size(), CV_32F);
  for (int y = 0; y < render8.rows; ++y) {
    const uint8_t* s = render8.ptr<uint8_t>(y);
    float* d = linear->ptr<float>(y);
    for (int x = 0; x < render8.cols; ++x) d[x] = linear_lut_[s[x]];
  }
}

cv::Mat CameraModel::Process(const cv::Mat& render8, int64_t frame_index) {
  Require(render8.type() == CV_8UC1 && render8.cols == render_camera_.width &&
              render8.rows == render_camera_.height,
          "CameraModel::Process: expected an 8-bit grey frame of the render camera's size");
  auto t0 = std::chrono::steady_clock::now();
  Linearise(render8, &linear_);
  if (remap_) remap_->Apply(linear_, &remapped_);
  remap_s_ += Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const ExposureSetting e = auto_exposure_.Next();
  chain_.Blur(remap_ ? remapped_ : linear_, &irradiance_);
  cv::Mat out;  // returned to the caller: a new image every frame
  chain_.Expose(irradiance_, e, frame_index, seed_, &out);
  chain_.Compress(&out);
  auto_exposure_.Observe(out);
  chain_s_ += Seconds(t0);
  exposures_.push_back({frame_index, e.exposure_ms, e.gain});
  return out;
}

}  // namespace abslam::sim
