// The photometric chain of a real camera, applied to the linear radiance of a rendered frame,
// in the order light meets the sensor:
//   irradiance (radiance x irradiance_scale, blurred by the lens PSF) -> vignetting (radial
//   polynomial) -> exposure time x gain -> shot noise (Poisson in electrons, Gaussian
//   approximation) and read noise -> fixed-pattern noise (per-pixel gain and offset, seeded per
//   camera) -> response curve -> 8-bit quantisation -> optional JPEG.
// Each stage has its own parameters (PhotometricOptions) and is a pure function of them, the
// frame index and the seed, so output is deterministic. Radiance 1 at the reference exposure
// and gain 1 fills the full well (output value 255). Pixels as in slam/geometry/camera.h.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/scenario/camera_options.h"

namespace abslam::sim {

// Per-frame exposure settings (AutoExposure decides them, or the scenario fixes them).
struct ExposureSetting {
  double exposure_ms = 5.0;
  double gain = 1.0;
};

class PhotometricChain {
 public:
  // width x height: the output image; (cx, cy): the principal point (vignetting centre).
  PhotometricChain(const PhotometricOptions& options, int width, int height, double cx, double cy);
  // Linear radiance (CV_32FC1, output size) -> CV_8UC1. frame_index and noise_seed pick the
  // temporal noise (frame-to-frame independent); the fixed pattern comes from camera_seed.
  cv::Mat Apply(const cv::Mat& radiance, const ExposureSetting& exposure, int64_t frame_index,
                uint64_t noise_seed) const;
  // Apply's stages, each one pass over the image (the benchmark times them one by one). Blur:
  // radiance -> irradiance (the lens PSF; a shallow copy without one). Expose: irradiance ->
  // 8-bit (vignetting, exposure x gain, shot and read noise, fixed pattern, response,
  // quantisation) into *out8, reallocated only when its size or type differs. Compress: JPEG
  // encode and decode in place, grey or BGR (nothing at jpeg_quality 0).
  void Blur(const cv::Mat& radiance, cv::Mat* irradiance) const;
  void Expose(const cv::Mat& irradiance, const ExposureSetting& exposure, int64_t frame_index,
              uint64_t noise_seed, cv::Mat* out8) const;
  void Compress(cv::Mat* out8) const;
  // The stages one at a time (tests): vignetting factor at a pixel, the fixed-pattern gain and
  // offset (electrons) at a pixel, the 8-bit output of a normalised sensor value.
  double Vignetting(int x, int y) const;
  float PixelGain(int x, int y) const { return prnu_.at<float>(y, x); }
  float PixelOffset(int x, int y) const { return dsnu_.at<float>(y, x); }
  uint8_t Quantise(double sensor_value) const;
  const PhotometricOptions& options() const { return options_; }
  // Vignetting map normalised to 1 at its maximum (DSO's vignette.png), CV_16UC1.
  cv::Mat VignetteImage16() const;
  std::vector<uint8_t> VignettePng() const;  // the same, PNG encoded
  // DSO's pcalib.txt: 256 values, G^-1(i) for output value i, scaled to [0, 255].
  std::string PcalibText() const;

 private:
  PhotometricOptions options_;
  int width_, height_;
  cv::Mat vignetting_;        // CV_32F, V(x, y) * irradiance_scale * full well
  cv::Mat prnu_, dsnu_;       // CV_32F: 1 + gain deviation; offset in electrons
  std::vector<uint8_t> lut_;  // normalised sensor value * (size - 1) -> 8-bit output
};

// A table of standard normal samples (own Box-Muller over a fixed mt19937_64, the same on every
// build) and the start of row `row` of a frame's noise stream.
const std::vector<float>& GaussianTable();
size_t NoiseRowStart(uint64_t seed, int64_t frame_index, int row, int stream, int width);

}  // namespace abslam::sim
