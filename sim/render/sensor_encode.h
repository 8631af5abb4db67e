// Camera sensor model applied to linear radiance: gain, contrast, vignetting, shot and read
// noise, sRGB encoding and quantisation to 8 bits. The same model runs in GLSL (gl_shaders.h,
// colour output) and here on the CPU (grey output: cheaper than per fragment on llvmpipe).
// Pixels as in slam/geometry/camera.h (row 0 = top); radiance is linear, 1 = white.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace abslam::sim {

struct SensorSettings {
  float gain = 1.0f;
  float contrast = 1.0f;
  float contrast_mean = 0.18f;  // linear level the contrast pulls towards
  float vignetting = 0.0f;
  float full_well_electrons = 0.0f;  // 0 = no shot noise
  float read_sigma = 0.0f;           // grey levels
  uint32_t seed = 0;
};

// The standard normal table both implementations read: kNoiseWidth x kNoiseHeight pairs of
// int8 values in units of 1/32 (range +-3.97), from a fixed mt19937 and our own Box-Muller, so
// identical on every build. Pixel (x, y) of a frame with seed s reads the pair at
// ((x + (s & 1023)) & 1023, (y + ((s >> 10) & 511)) & 511): .x drives shot, .y read noise.
inline constexpr int kNoiseWidth = 1024;
inline constexpr int kNoiseHeight = 512;
const std::vector<int8_t>& NoiseTable();

// Linear CV_32F radiance (before gain) to CV_8UC1 sensor values. center: principal point
// (vignetting centre), pixels.
cv::Mat EncodeSensorGrey(const cv::Mat& linear, const SensorSettings& sensor, double center_x,
                         double center_y);

}  // namespace abslam::sim
