// CPU twin of SensorOut in gl_shaders.h (grey). Eight pixels at a time with AVX2 (chosen at run
// time), four with SSE2 (x86-64 baseline, so no -march flags); a scalar loop elsewhere gives the
// same values. The noise is read from the table in place. (No AVX-512 path: the four square roots
// per pixel bound it, and they cost the same per lane.)
#include "sim/render/sensor_encode.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

#ifdef __SSE2__
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define ABSLAM_SENSOR_AVX2 1
#endif

namespace abslam::sim {
namespace {

// sRGB encoding, as in the shader: exact toe, three-square-root fit above it.
inline float Srgb(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  const float s1 = std::sqrt(x), s2 = std::sqrt(s1), s3 = std::sqrt(s2);
  return x <= 0.0031308f ? 12.92f * x : 0.585122381f * s1 + 0.783140355f * s2 - 0.368262736f * s3;
}

struct Constants {
  float gain_contrast, offset, vig_scale, shot_scale, read_sigma;
};

inline uint8_t EncodeOne(float linear, float vig, float n_shot, float n_read, const Constants& k) {
  float x = (linear * k.gain_contrast + k.offset) * vig;
  x = std::max(x, 0.0f);
  x += n_shot * std::sqrt(x * k.shot_scale);
  const float e = Srgb(x) * 255.0f + n_read * k.read_sigma + 0.5f;
  return static_cast<uint8_t>(std::clamp(e, 0.0f, 255.5f));
}

#ifdef ABSLAM_SENSOR_AVX2
// Eight pixels at a time on CPUs with AVX2 (chosen at run time). The same operations in the
// same order as the SSE2 and scalar paths (no FMA), so the output bytes are identical.
__attribute__((target("avx2"))) int EncodeRowAvx2(const float* src, const float* dx2, float dy2,
                                                  const int8_t* nrow, int w, const Constants& k,
                                                  uint8_t* dst) {
  const __m256 gc = _mm256_set1_ps(k.gain_contrast), off = _mm256_set1_ps(k.offset);
  const __m256 shot = _mm256_set1_ps(k.shot_scale), read = _mm256_set1_ps(k.read_sigma);
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  const __m256 toe = _mm256_set1_ps(0.0031308f), c_toe = _mm256_set1_ps(12.92f);
  const __m256 c1 = _mm256_set1_ps(0.585122381f), c2 = _mm256_set1_ps(0.783140355f);
  const __m256 c3 = _mm256_set1_ps(0.368262736f), c255 = _mm256_set1_ps(255.0f);
  const __m256 half = _mm256_set1_ps(0.5f), top = _mm256_set1_ps(255.5f);
  const __m256 vig_scale = _mm256_set1_ps(k.vig_scale), vdy2 = _mm256_set1_ps(dy2);
  const __m256 inv32 = _mm256_set1_ps(1.0f / 32.0f);
  int x = 0;
  for (; x + 8 <= w; x += 8) {
    // 16 int8 noise values (shot, read) x 8 -> two vectors of pairs -> shot and read vectors.
    const __m128i n8 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(nrow + 2 * x));
    const __m256 p03 = _mm256_cvtepi32_ps(_mm256_cvtepi8_epi32(n8));
    const __m256 p47 = _mm256_cvtepi32_ps(_mm256_cvtepi8_epi32(_mm_srli_si128(n8, 8)));
    // Within 128-bit lanes: [s0 s1 s4 s5 | s2 s3 s6 s7]; the 64-bit permute restores order.
    const __m256 s_mixed = _mm256_shuffle_ps(p03, p47, _MM_SHUFFLE(2, 0, 2, 0));
    const __m256 r_mixed = _mm256_shuffle_ps(p03, p47, _MM_SHUFFLE(3, 1, 3, 1));
    const __m256 n_shot = _mm256_mul_ps(
        _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(s_mixed), 0xD8)), inv32);
    const __m256 n_read = _mm256_mul_ps(
        _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(r_mixed), 0xD8)), inv32);
    const __m256 vig =
        _mm256_sub_ps(one, _mm256_mul_ps(vig_scale, _mm256_add_ps(_mm256_loadu_ps(dx2 + x), vdy2)));
    __m256 v = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(src + x), gc), off), vig);
    v = _mm256_max_ps(v, zero);
    v = _mm256_add_ps(v, _mm256_mul_ps(n_shot, _mm256_sqrt_ps(_mm256_mul_ps(v, shot))));
    v = _mm256_min_ps(_mm256_max_ps(v, zero), one);
    const __m256 s1 = _mm256_sqrt_ps(v), s2 = _mm256_sqrt_ps(s1), s3 = _mm256_sqrt_ps(s2);
    const __m256 fit = _mm256_sub_ps(_mm256_add_ps(_mm256_mul_ps(c1, s1), _mm256_mul_ps(c2, s2)),
                                     _mm256_mul_ps(c3, s3));
    const __m256 is_toe = _mm256_cmp_ps(v, toe, _CMP_LE_OQ);
    const __m256 enc = _mm256_blendv_ps(fit, _mm256_mul_ps(c_toe, v), is_toe);
    __m256 e =
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(enc, c255), _mm256_mul_ps(n_read, read)), half);
    e = _mm256_min_ps(_mm256_max_ps(e, zero), top);
    const __m256i q = _mm256_cvttps_epi32(e);
    const __m128i q16 = _mm_packs_epi32(_mm256_castsi256_si128(q), _mm256_extracti128_si256(q, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + x), _mm_packus_epi16(q16, q16));
  }
  return x;
}

bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

// Pixels [0, n) of a row span: src, dx2 and dst at the span's first pixel, noise at its first
// (shot, read) pair.
void EncodeSpan(const float* src, const float* dx2, float dy2, const int8_t* noise, int n,
                const Constants& k, uint8_t* dst) {
  int x = 0;
#ifdef ABSLAM_SENSOR_AVX2
  if (HasAvx2()) x = EncodeRowAvx2(src, dx2, dy2, noise, n, k, dst);
#endif
#ifdef __SSE2__
  const __m128 gc = _mm_set1_ps(k.gain_contrast), off = _mm_set1_ps(k.offset);
  const __m128 shot = _mm_set1_ps(k.shot_scale), read = _mm_set1_ps(k.read_sigma);
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f), toe = _mm_set1_ps(0.0031308f);
  const __m128 c_toe = _mm_set1_ps(12.92f), c1 = _mm_set1_ps(0.585122381f);
  const __m128 c2 = _mm_set1_ps(0.783140355f), c3 = _mm_set1_ps(0.368262736f);
  const __m128 c255 = _mm_set1_ps(255.0f), half = _mm_set1_ps(0.5f), top = _mm_set1_ps(255.5f);
  const __m128 vig_scale = _mm_set1_ps(k.vig_scale), vdy2 = _mm_set1_ps(dy2);
  const __m128 inv32 = _mm_set1_ps(1.0f / 32.0f);
  for (x = x - x % 4; x + 4 <= n; x += 4) {
    // Noise pairs (shot, read) of 4 pixels: 8 int8 -> 8 int32 -> two float vectors.
    __m128i n8 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(noise + 2 * x));
    const __m128i n16 = _mm_srai_epi16(_mm_unpacklo_epi8(n8, n8), 8);
    const __m128 p01 = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(n16, n16), 16));
    const __m128 p23 = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpackhi_epi16(n16, n16), 16));
    const __m128 n_shot = _mm_mul_ps(_mm_shuffle_ps(p01, p23, _MM_SHUFFLE(2, 0, 2, 0)), inv32);
    const __m128 n_read = _mm_mul_ps(_mm_shuffle_ps(p01, p23, _MM_SHUFFLE(3, 1, 3, 1)), inv32);
    const __m128 vig =
        _mm_sub_ps(one, _mm_mul_ps(vig_scale, _mm_add_ps(_mm_loadu_ps(dx2 + x), vdy2)));
    __m128 v = _mm_mul_ps(_mm_add_ps(_mm_mul_ps(_mm_loadu_ps(src + x), gc), off), vig);
    v = _mm_max_ps(v, zero);
    v = _mm_add_ps(v, _mm_mul_ps(n_shot, _mm_sqrt_ps(_mm_mul_ps(v, shot))));
    v = _mm_min_ps(_mm_max_ps(v, zero), one);
    const __m128 s1 = _mm_sqrt_ps(v), s2 = _mm_sqrt_ps(s1), s3 = _mm_sqrt_ps(s2);
    const __m128 fit =
        _mm_sub_ps(_mm_add_ps(_mm_mul_ps(c1, s1), _mm_mul_ps(c2, s2)), _mm_mul_ps(c3, s3));
    const __m128 is_toe = _mm_cmple_ps(v, toe);
    const __m128 enc =
        _mm_or_ps(_mm_and_ps(is_toe, _mm_mul_ps(c_toe, v)), _mm_andnot_ps(is_toe, fit));
    __m128 e = _mm_add_ps(_mm_add_ps(_mm_mul_ps(enc, c255), _mm_mul_ps(n_read, read)), half);
    e = _mm_min_ps(_mm_max_ps(e, zero), top);
    const __m128i q = _mm_cvttps_epi32(e);
    const __m128i q16 = _mm_packs_epi32(q, q);
    const __m128i q8 = _mm_packus_epi16(q16, q16);
    const int packed = _mm_cvtsi128_si32(q8);
    std::memcpy(dst + x, &packed, 4);
  }
#endif
  for (; x < n; ++x) {
    const float vig = 1.0f - k.vig_scale * (dx2[x] + dy2);
    dst[x] =
        EncodeOne(src[x], vig, noise[2 * x] * (1.0f / 32.0f), noise[2 * x + 1] * (1.0f / 32.0f), k);
  }
}

}  // namespace

const std::vector<int8_t>& NoiseTable() {
  static const std::vector<int8_t> table = [] {
    std::mt19937 rng(20240607u);
    std::vector<int8_t> values(static_cast<size_t>(kNoiseWidth) * kNoiseHeight * 2);
    for (size_t i = 0; i < values.size(); i += 2) {
      const double u1 = (rng() + 0.5) / 4294967296.0, u2 = (rng() + 0.5) / 4294967296.0;
      const double r = std::sqrt(-2.0 * std::log(u1));
      for (int k = 0; k < 2; ++k) {
        const double g = r * (k == 0 ? std::cos(2 * M_PI * u2) : std::sin(2 * M_PI * u2));
        values[i + k] = static_cast<int8_t>(std::clamp(std::lround(g * 32.0), -127L, 127L));
      }
    }
    return values;
  }();
  return table;
}

cv::Mat EncodeSensorGrey(const cv::Mat& linear, const SensorSettings& s, double center_x,
                         double center_y) {
  if (linear.type() != CV_32FC1) throw std::invalid_argument("EncodeSensorGrey: expected CV_32F");
  const int w = linear.cols, h = linear.rows;
  cv::Mat out(h, w, CV_8UC1);
  // mix(mean, c * gain, contrast) = c * gain * contrast + mean * (1 - contrast)
  Constants k;
  k.gain_contrast = s.gain * s.contrast;
  k.offset = s.contrast_mean * (1.0f - s.contrast);
  const double r2 = std::pow(std::max(center_x, w - 1 - center_x), 2) +
                    std::pow(std::max(center_y, h - 1 - center_y), 2);
  k.vig_scale = static_cast<float>(s.vignetting / r2);
  k.shot_scale = s.full_well_electrons > 0 ? s.gain / s.full_well_electrons : 0.0f;
  k.read_sigma = s.read_sigma;
  const std::vector<int8_t>& noise = NoiseTable();
  const int ox = static_cast<int>(s.seed & (kNoiseWidth - 1));
  const int oy = static_cast<int>((s.seed >> 10) & (kNoiseHeight - 1));
  std::vector<float> dx2(w);
  for (int x = 0; x < w; ++x) dx2[x] = static_cast<float>((x - center_x) * (x - center_x));
  for (int y = 0; y < h; ++y) {
    const float dy2 = static_cast<float>((y - center_y) * (y - center_y));
    // This row's noise pairs straight from the table, in runs up to its right edge (wrapping).
    const int8_t* table_row =
        noise.data() + static_cast<size_t>((y + oy) & (kNoiseHeight - 1)) * kNoiseWidth * 2;
    const float* src = linear.ptr<float>(y);
    uint8_t* dst = out.ptr<uint8_t>(y);
    for (int x = 0; x < w;) {
      const int tx = (x + ox) & (kNoiseWidth - 1);
      const int run = std::min(w - x, kNoiseWidth - tx);
      EncodeSpan(src + x, dx2.data() + x, dy2, table_row + 2 * tx, run, k, dst + x);
      x += run;
    }
  }
  return out;
}

}  // namespace abslam::sim
