// Photometric chain: per-pixel constants (vignetting x sensitivity, fixed pattern) built once,
// the response curve and quantisation folded into one table; per frame one pass over the pixels.
#include "sim/sensors/photometric_chain.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

constexpr size_t kGaussianTableSize = size_t(1) << 20;
constexpr int kLutSize = 65536;

uint64_t Mix(uint64_t x) {  // splitmix64 finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

const std::vector<float>& GaussianTable() {
  static const std::vector<float> table = [] {
    std::mt19937_64 rng(0x5EED0F1A7E5ull);
    std::vector<float> t(kGaussianTableSize);
    for (size_t i = 0; i < t.size(); i += 2) {
      const double u1 = (double(rng() >> 11) + 0.5) * 0x1p-53;
      const double u2 = (double(rng() >> 11) + 0.5) * 0x1p-53;
      const double r = std::sqrt(-2.0 * std::log(u1));
      t[i] = float(r * std::cos(2.0 * M_PI * u2));
      t[i + 1] = float(r * std::sin(2.0 * M_PI * u2));
    }
    return t;
  }();
  return table;
}

size_t NoiseRowStart(uint64_t seed, int64_t frame_index, int row, int stream, int width) {
  const uint64_t h =
      Mix(Mix(Mix(seed) ^ uint64_t(frame_index)) ^ (uint64_t(row) << 2 | uint64_t(stream)));
  return size_t(h % (kGaussianTableSize - size_t(width)));
}

PhotometricChain::PhotometricChain(const PhotometricOptions& o, int width, int height, double cx,
                                   double cy)
    : options_(o), width_(width), height_(height) {
  o.Check();
  const double r2_corner = std::pow(std::max(cx + 0.5, width - 0.5 - cx), 2) +
                           std::pow(std::max(cy + 0.5, height - 0.5 - cy), 2);
  vignetting_.create(height, width, CV_32F);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2_corner;
      const double v = 1.0 + r2 * (o.vignetting[0] + r2 * (o.vignetting[1] + r2 * o.vignetting[2]));
      vignetting_.at<float>(y, x) = float(v * o.irradiance_scale * o.full_well_electrons);
    }
  }
  // Fixed pattern from the camera's own rows of the table (frame -1, streams 2 and 3): the same
  // camera seed gives the same pattern.
  const std::vector<float>& g = GaussianTable();
  prnu_.create(height, width, CV_32F);
  dsnu_.create(height, width, CV_32F);
  for (int y = 0; y < height; ++y) {
    const size_t a = NoiseRowStart(o.camera_seed, -1, y, 2, width);
    const size_t b = NoiseRowStart(o.camera_seed, -1, y, 3, width);
    for (int x = 0; x < width; ++x) {
      prnu_.at<float>(y, x) = float(1.0 + o.prnu * g[a + size_t(x)]);
      dsnu_.at<float>(y, x) = float(o.dsnu_electrons * g[b + size_t(x)]);
    }
  }
  lut_.resize(kLutSize);
  for (int i = 0; i < kLutSize; ++i) {
    const double out =
        o.black_level + (255.0 - o.black_level) * o.response.Apply(double(i) / (kLutSize - 1));
    lut_[size_t(i)] = uint8_t(std::clamp(std::lround(out), 0L, 255L));
  }
}

double PhotometricChain::Vignetting(int x, int y) const {
  return vignetting_.at<float>(y, x) / (options_.irradiance_scale * options_.full_well_electrons);
}

uint8_t PhotometricChain::Quantise(double v) const {
  const double c = std::clamp(v, 0.0, 1.0);
  return lut_[size_t(c * (kLutSize - 1) + 0.5)];
}

cv::Mat PhotometricChain::Apply(const cv::Mat& radiance, const ExposureSetting& e,
                                int64_t frame_index, uint64_t noise_seed) const {
  cv::Mat irradiance, out;
  Blur(radiance, &irradiance);
  Expose(irradiance, e, frame_index, noise_seed, &out);
  Compress(&out);
  return out;
}

void PhotometricChain::Blur(const cv::Mat& radiance, cv::Mat* irradiance) const {
  Require(radiance.type() == CV_32FC1 && radiance.cols == width_ && radiance.rows == height_,
          "PhotometricChain::Apply: expected CV_32F radiance of the output size");
  if (options_.psf_sigma_px > 0.0) {
    cv::GaussianBlur(radiance, *irradiance, cv::Size(), options_.psf_sigma_px,
                     options_.psf_sigma_px, cv::BORDER_REPLICATE);
  } else {
    *irradiance = radiance;
  }
}

void PhotometricChain::Expose(const cv::Mat& irradiance, const ExposureSetting& e,
                              int64_t frame_index, uint64_t noise_seed, cv::Mat* out8) const {
  Require(irradiance.type() == CV_32FC1 && irradiance.cols == width_ && irradiance.rows == height_,
          "PhotometricChain::Apply: expected CV_32F radiance of the output size");
  const float exposure = float(e.exposure_ms / options_.reference_exposure_ms);
  const float to_unit = float(e.gain / options_.full_well_electrons * (kLutSize - 1));
  const float read = float(options_.read_noise_electrons);
  const float shot = options_.shot_noise ? 1.0f : 0.0f;
  const float lut_max = float(kLutSize - 1);
  const std::vector<float>& g = GaussianTable();
  out8->create(height_, width_, CV_8UC1);
  // Two loops per row: the arithmetic into a row of table indices (four pixels at a time with
  // SSE2: the same IEEE operations in the same order as the scalar tail, so the same bytes),
  // then the table lookups.
  const int w = width_;  // locals: the stores below may not alias them
  const uint8_t* lut = lut_.data();
  std::vector<int32_t> index(static_cast<size_t>(w) + 4);
  int32_t* idx = index.data();
  for (int y = 0; y < height_; ++y) {
    const float* src = irradiance.ptr<float>(y);
    const float* vig = vignetting_.ptr<float>(y);
    const float* pg = prnu_.ptr<float>(y);
    const float* po = dsnu_.ptr<float>(y);
    const float* n_shot = g.data() + NoiseRowStart(noise_seed, frame_index, y, 0, width_);
    const float* n_read = g.data() + NoiseRowStart(noise_seed, frame_index, y, 1, width_);
    int x = 0;
#ifdef __SSE2__
    const __m128 v_zero = _mm_setzero_ps(), v_exposure = _mm_set1_ps(exposure),
                 v_shot = _mm_set1_ps(shot), v_read = _mm_set1_ps(read),
                 v_unit = _mm_set1_ps(to_unit), v_max = _mm_set1_ps(lut_max),
                 v_half = _mm_set1_ps(0.5f);
    for (; x + 4 <= w; x += 4) {
      const __m128 mu = _mm_mul_ps(
          _mm_mul_ps(_mm_max_ps(_mm_loadu_ps(src + x), v_zero), _mm_loadu_ps(vig + x)), v_exposure);
      __m128 n = _mm_add_ps(
          _mm_add_ps(mu, _mm_mul_ps(_mm_mul_ps(v_shot, _mm_sqrt_ps(mu)), _mm_loadu_ps(n_shot + x))),
          _mm_mul_ps(v_read, _mm_loadu_ps(n_read + x)));
      n = _mm_add_ps(_mm_mul_ps(n, _mm_loadu_ps(pg + x)), _mm_loadu_ps(po + x));
      const __m128 i =
          _mm_add_ps(_mm_min_ps(_mm_max_ps(_mm_mul_ps(n, v_unit), v_zero), v_max), v_half);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(idx + x), _mm_cvttps_epi32(i));
    }
#endif
    for (; x < w; ++x) {
      const float mu = std::max(src[x], 0.0f) * vig[x] * exposure;  // electrons
      float n = mu + shot * std::sqrt(mu) * n_shot[x] + read * n_read[x];
      n = n * pg[x] + po[x];
      idx[x] = int32_t(std::min(std::max(n * to_unit, 0.0f), lut_max) + 0.5f);
    }
    uint8_t* dst = out8->ptr<uint8_t>(y);
    for (x = 0; x < w; ++x) dst[x] = lut[idx[x]];
  }
}

void PhotometricChain::Compress(cv::Mat* out8) const {
  if (options_.jpeg_quality <= 0) return;
  std::vector<uint8_t> buf;
  cv::imencode(".jpg", *out8, buf, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality});
  *out8 = cv::imdecode(buf, out8->channels() == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
}

cv::Mat PhotometricChain::VignetteImage16() const {
  double max_v = 0.0;
  cv::minMaxLoc(vignetting_, nullptr, &max_v);
  cv::Mat out;
  vignetting_.convertTo(out, CV_16U, 65535.0 / max_v);
  return out;
}

std::vector<uint8_t> PhotometricChain::VignettePng() const {
  std::vector<uint8_t> png;
  cv::imencode(".png", VignetteImage16(), png);
  return png;
}

std::string PhotometricChain::PcalibText() const {
  std::string s;
  const double b = options_.black_level;
  for (int i = 0; i < 256; ++i) {
    const double out = std::clamp((i - b) / (255.0 - b), 0.0, 1.0);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.6f", i ? " " : "", 255.0 * options_.response.Inverse(out));
    s += buf;
  }
  return s + "\n";
}

}  // namespace abslam::sim
