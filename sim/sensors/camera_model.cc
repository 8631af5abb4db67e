// Camera model orchestration and the presets.
#include "sim/sensors/camera_model.h"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

// Seed of channel c's noise: the seed itself for channel 0 (grey output is channel 0).
uint64_t ChannelSeed(uint64_t seed, int c) { return seed ^ (uint64_t(c) * 0x9E3779B97F4A7C15ull); }

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

CameraModel::CameraModel(const CameraModelOptions& options, const PinholeCamera& output,
                         double initial_exposure_ms, uint64_t seed, int channels)
    : options_(options),
      lens_(LensModel::FromPinhole(output, options.lens, options.distortion)),
      render_camera_(output),
      auto_exposure_(options.auto_exposure, {initial_exposure_ms, options.gain},
                     options.photometric.response),
      seed_(seed) {
  options.Check();
  Require(channels == 1 || channels == 3, "CameraModel: expected 1 or 3 channels");
  // Channel 0 keeps the camera's seed (a grey camera's pattern); the others take their own.
  for (int c = 0; c < channels; ++c) {
    PhotometricOptions p = options.photometric;
    p.camera_seed = ChannelSeed(p.camera_seed, c);
    chains_.emplace_back(p, output.width, output.height, output.cx, output.cy);
  }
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

void CameraModel::ProcessPlane(const cv::Mat& plane8, const ExposureSetting& e, int64_t frame_index,
                               int channel, cv::Mat* out8) {
  auto t0 = std::chrono::steady_clock::now();
  Linearise(plane8, &linear_);
  if (remap_) remap_->Apply(linear_, &remapped_);
  remap_s_ += Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const PhotometricChain& chain = chains_[size_t(channel)];
  chain.Blur(remap_ ? remapped_ : linear_, &irradiance_);
  chain.Expose(irradiance_, e, frame_index, ChannelSeed(seed_, channel), out8);
  chain_s_ += Seconds(t0);
}

cv::Mat CameraModel::Process(const cv::Mat& render8, int64_t frame_index) {
  const int channels = int(chains_.size());
  Require(render8.type() == CV_8UC(channels) && render8.cols == render_camera_.width &&
              render8.rows == render_camera_.height,
          channels == 1
              ? "CameraModel::Process: expected an 8-bit grey frame of the render camera's size"
              : "CameraModel::Process: expected an 8-bit BGR frame of the render camera's size");
  const ExposureSetting e = auto_exposure_.Next();
  cv::Mat out;  // returned to the caller: a new image every frame
  if (channels == 1) {
    ProcessPlane(render8, e, frame_index, 0, &out);
  } else {
    cv::split(render8, planes_);
    std::vector<cv::Mat> done(planes_.size());
    for (int c = 0; c < channels; ++c)
      ProcessPlane(planes_[size_t(c)], e, frame_index, c, &done[size_t(c)]);
    cv::merge(done, out);
  }
  const auto t0 = std::chrono::steady_clock::now();
  chains_.front().Compress(&out);
  if (channels == 1) {
    auto_exposure_.Observe(out);
  } else {
    cv::cvtColor(out, grey_, cv::COLOR_BGR2GRAY);
    auto_exposure_.Observe(grey_);
  }
  chain_s_ += Seconds(t0);
  exposures_.push_back({frame_index, e.exposure_ms, e.gain});
  return out;
}

}  // namespace abslam::sim
