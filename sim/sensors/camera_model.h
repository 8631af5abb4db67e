// The camera on top of the renderer, composed of its stages: the renderer draws a clean frame
// (its own noise, vignetting and contrast off; 8-bit sRGB-encoded), which is linearised, remapped
// through the lens (lens_remap.h, when the lens distorts), and run through the photometric chain
// (photometric_chain.h) at the exposure the auto-exposure (auto_exposure.h) chose. Presets
// (camera.preset) fill these options and the camera geometry; explicit scenario keys override.
// Frames must be processed in order (the auto-exposure meters each one for the later ones).
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/sensors/auto_exposure.h"
#include "sim/sensors/lens_model.h"
#include "sim/sensors/lens_remap.h"
#include "sim/sensors/photometric_chain.h"
#include "slam/geometry/camera.h"

namespace abslam::sim {

struct FrameExposure {
  int64_t index = 0;
  double exposure_ms = 0.0, gain = 1.0;
};

class CameraModel {
 public:
  // output: the written image's pinhole intrinsics (PinholeCamera::FromHfov of the scenario);
  // seed: the scenario's (temporal noise; the fixed pattern takes camera_seed); channels: 1
  // (grey) or 3 (BGR: each channel its own shot, read and fixed-pattern noise, one exposure).
  CameraModel(const CameraModelOptions& options, const PinholeCamera& output,
              double initial_exposure_ms, uint64_t seed, int channels = 1);
  // The view the renderer must draw: wider than the output when the lens distorts.
  const PinholeCamera& render_camera() const { return render_camera_; }
  // The calibration written for the sequence: the output intrinsics and the distortion (radtan
  // k1, k2, p1, p2, k3 or equidistant k1..k4).
  PinholeCamera calib_camera() const { return lens_.ToSlamCamera(); }
  const LensModel& lens() const { return lens_; }
  // Renderer frame (CV_8UC1 or, with 3 channels, CV_8UC3 BGR; render_camera() size, clean) ->
  // the camera's frame of the same type. The auto-exposure meters its grey (luma) image.
  cv::Mat Process(const cv::Mat& render8, int64_t frame_index);
  // Its first stage: the renderer's 8-bit sRGB codes -> linear radiance (CV_32F, a table).
  void Linearise(const cv::Mat& render8, cv::Mat* linear) const;
  // Metric depth of the render camera (CV_32F) -> the output's pixels (nearest neighbour: no
  // blending across depth edges); unchanged without a lens remap.
  cv::Mat RemapDepth(const cv::Mat& depth) const;
  const std::vector<FrameExposure>& exposures() const { return exposures_; }
  const PhotometricChain& chain() const { return chains_.front(); }
  // Seconds spent in the stages so far: linearise + remap, photometric chain, metering.
  double remap_s() const { return remap_s_; }
  double chain_s() const { return chain_s_; }

 private:
  CameraModelOptions options_;
  LensModel lens_;
  PinholeCamera render_camera_;
  std::unique_ptr<LensRemap> remap_;
  std::vector<PhotometricChain> chains_;  // one per channel
  AutoExposure auto_exposure_;
  uint64_t seed_;
  std::vector<float> linear_lut_;  // 8-bit sRGB -> linear
  std::vector<FrameExposure> exposures_;
  cv::Mat linear_, remapped_, irradiance_, grey_;  // per-frame buffers, reused
  std::vector<cv::Mat> planes_;                    // colour: the channels in and out
  // One channel: linearise, remap, PSF and the exposure pass into *out8.
  void ProcessPlane(const cv::Mat& plane8, const ExposureSetting& e, int64_t frame_index,
                    int channel, cv::Mat* out8);
  double remap_s_ = 0.0, chain_s_ = 0.0;
};

}  // namespace abslam::sim
