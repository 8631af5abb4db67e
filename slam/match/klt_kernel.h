// The KLT kernel of klt.cc, compiled twice: klt_avx2.cc (with -mavx2) and klt_base.cc (for any
// x86-64), each into the namespace KLT_KERNEL_NS. Both do the same float operations in the same
// order on 8-float lanes, so they give the same bytes; KltTrack picks one by the CPU. Include
// only from those two files.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <vector>
#if defined(__AVX2__) || defined(__SSE2__)
#include <immintrin.h>
#endif

#include "slam/match/klt.h"

// The 8-float vectors stay inside the kernel: their ABI across calls does not matter.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace abslam::KLT_KERNEL_NS {

namespace {

// Eight floats, lane by lane (GCC vector extension): the same operations whatever the
// instruction set, so every build gives the same numbers.
typedef float F8 __attribute__((vector_size(32)));
typedef uint8_t U8 __attribute__((vector_size(8)));
typedef int32_t I8 __attribute__((vector_size(32)));

constexpr int RoundUp8(int n) { return (n + kKltLanes - 1) / kKltLanes * kKltLanes; }

inline F8 Load8(const uint8_t* p) {
#ifdef __AVX2__
  const __m256 v = _mm256_cvtepi32_ps(
      _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
  F8 f;
  std::memcpy(&f, &v, sizeof f);
  return f;
#elif defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  const __m128i w16 = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), zero);
  const __m128 lo = _mm_cvtepi32_ps(_mm_unpacklo_epi16(w16, zero));
  const __m128 hi = _mm_cvtepi32_ps(_mm_unpackhi_epi16(w16, zero));
  F8 f;
  std::memcpy(&f, &lo, sizeof lo);
  std::memcpy(reinterpret_cast<char*>(&f) + sizeof lo, &hi, sizeof hi);
  return f;
#else
  U8 u;
  std::memcpy(&u, p, sizeof u);
  return __builtin_convertvector(__builtin_convertvector(u, I8), F8);
#endif
}
inline F8 LoadF(const float* p) {
  F8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void StoreF(float* p, F8 v) { std::memcpy(p, &v, sizeof v); }
inline float Sum(F8 v) {
  float s = 0.f;
  for (int i = 0; i < kKltLanes; ++i) s += v[i];
  return s;
}

// Bilinear weights of the sub-pixel offset (ax, ay) in [0, 1).
struct Bilinear {
  F8 w00, w01, w10, w11;
  Bilinear(float ax, float ay) {
    const float a00 = (1.f - ax) * (1.f - ay), a01 = ax * (1.f - ay), a10 = (1.f - ax) * ay,
                a11 = ax * ay;
    w00 = F8{} + a00, w01 = F8{} + a01, w10 = F8{} + a10, w11 = F8{} + a11;
  }
  F8 At(const uint8_t* p, size_t step) const {
    return w00 * Load8(p) + w01 * Load8(p + 1) + w10 * Load8(p + step) + w11 * Load8(p + step + 1);
  }
};

// A point's template at one level: intensities and Scharr gradients (intensity per pixel) of
// the window, rows padded to `stride` with zero gradients, the patch they come from (one pixel
// wider on each side), and the 2x2 normal matrix. Buffers sized once per KltTrack call.
struct Template {
  explicit Template(int w) : stride(RoundUp8(w + 2)) {
    const size_t window = static_cast<size_t>(w) * stride;
    buf.assign(3 * window + static_cast<size_t>(w + 2) * stride + 2 * kKltLanes, 0.f);
    t = buf.data(), gx = t + window, gy = gx + window, patch = gy + window;
  }
  int stride;
  std::vector<float> buf;
  float *t, *gx, *gy, *patch;
  float a11 = 0, a12 = 0, a22 = 0;
};

// The window at integer top-left (x, y) of `img` (level coordinates, border readable) with the
// sub-pixel offset (ax, ay): the template and its gradients from a patch one pixel wider.
void MakeTemplate(const cv::Mat& img, int x, int y, float ax, float ay, int w, Template* tp) {
  const int stride = tp->stride;
  const size_t step = img.step[0];
  const Bilinear bl(ax, ay);
  for (int r = 0; r < w + 2; ++r) {
    const uint8_t* row = img.data + static_cast<ptrdiff_t>(y - 1 + r) * img.step[0] + (x - 1);
    for (int c = 0; c < stride; c += kKltLanes)
      StoreF(tp->patch + r * stride + c, bl.At(row + c, step));
  }
  // Where the window reaches past the image, the border's mirrored content would move the wrong
  // way: its gradients are weighted by the share of the interpolated pixel inside the image
  // (as OpenCV's zero derivatives beyond the border do), and columns past the window's side get
  // zero gradients. Either way they then add nothing.
  float col_in[KltParams::kMaxWindow + 2 * kKltLanes], row_in = 1.f;
  const bool at_border = x < 0 || y < 0 || x + w >= img.cols || y + w >= img.rows;
  for (int c = 0; c < stride; ++c) {
    const auto in = [&](int u) { return u >= 0 && u < img.cols ? 1.f : 0.f; };
    col_in[c] = c >= w ? 0.f : at_border ? (1.f - ax) * in(x + c) + ax * in(x + c + 1) : 1.f;
  }
  F8 s11{}, s12{}, s22{};
  const F8 k3 = F8{} + 3.f, k10 = F8{} + 10.f, k32 = F8{} + (1.f / 32.f);
  for (int r = 0; r < w; ++r) {
    if (at_border) {
      const auto in = [&](int v) { return v >= 0 && v < img.rows ? 1.f : 0.f; };
      row_in = (1.f - ay) * in(y + r) + ay * in(y + r + 1);
    }
    const float* up = tp->patch + r * stride;
    const float* mid = up + stride;
    const float* down = mid + stride;
    float* t = tp->t + r * stride;
    float* gx = tp->gx + r * stride;
    float* gy = tp->gy + r * stride;
    for (int c = 0; c < stride; c += kKltLanes) {
      // Window column c is patch column c + 1.
      const F8 dx =
          (k3 * (LoadF(up + c + 2) - LoadF(up + c)) + k10 * (LoadF(mid + c + 2) - LoadF(mid + c)) +
           k3 * (LoadF(down + c + 2) - LoadF(down + c))) *
          k32;
      const F8 dy = (k3 * (LoadF(down + c) - LoadF(up + c)) +
                     k10 * (LoadF(down + c + 1) - LoadF(up + c + 1)) +
                     k3 * (LoadF(down + c + 2) - LoadF(up + c + 2))) *
                    k32;
      const F8 weight = LoadF(col_in + c) * row_in;
      const F8 gxv = dx * weight, gyv = dy * weight;
      StoreF(t + c, LoadF(mid + c + 1));
      StoreF(gx + c, gxv);
      StoreF(gy + c, gyv);
      s11 += gxv * gxv;
      s12 += gxv * gyv;
      s22 += gyv * gyv;
    }
  }
  tp->a11 = Sum(s11), tp->a12 = Sum(s12), tp->a22 = Sum(s22);
}

// b = sum over the window of (J(window at integer (x, y), offset (ax, ay)) - T) * gradient.
void Mismatch(const cv::Mat& img, int x, int y, float ax, float ay, int w, const Template& tp,
              float* b1, float* b2) {
  const int stride = tp.stride;
  const size_t step = img.step[0];
  const Bilinear bl(ax, ay);
  F8 s1{}, s2{};
  for (int r = 0; r < w; ++r) {
    const uint8_t* row = img.data + static_cast<ptrdiff_t>(y + r) * img.step[0] + x;
    const float* t = tp.t + r * stride;
    const float* gx = tp.gx + r * stride;
    const float* gy = tp.gy + r * stride;
    for (int c = 0; c < stride; c += kKltLanes) {
      const F8 d = bl.At(row + c, step) - LoadF(t + c);
      s1 += d * LoadF(gx + c);
      s2 += d * LoadF(gy + c);
    }
  }
  *b1 = Sum(s1), *b2 = Sum(s2);
}

// One level, OpenCV's LKTrackerInvoker step by step: returns false where the point is lost
// (outside the reach of the window, too little texture, or drifting out), with *next at the
// last position reached. prev, next: the window's centre in level pixels.
bool TrackLevel(const cv::Mat& from, const cv::Mat& to, cv::Point2f prev, cv::Point2f* next,
                const KltParams& p, Template* tp) {
  const int w = p.window;
  const float half = (w - 1) * 0.5f;
  const cv::Point2f tl = prev - cv::Point2f(half, half);
  const int ix = cvFloor(tl.x), iy = cvFloor(tl.y);
  if (ix < -w || ix >= from.cols || iy < -w || iy >= from.rows) return false;
  MakeTemplate(from, ix, iy, tl.x - ix, tl.y - iy, w, tp);
  // OpenCV's units: its gradients are 32 times these, its sums scaled by 2^-20.
  const double area = static_cast<double>(w) * w;
  const float a11 = tp->a11, a12 = tp->a12, a22 = tp->a22;
  const float det = a11 * a22 - a12 * a12;
  const float min_eig =
      (a22 + a11 - std::sqrt((a11 - a22) * (a11 - a22) + 4.f * a12 * a12)) / (2.f * area);
  if (min_eig / 1024.0 < p.min_eigen || det / (1024.0 * 1024.0) < FLT_EPSILON) return false;
  const float inv_det = 1.f / det;
  const double eps2 = p.epsilon * p.epsilon;
  cv::Point2f pt = *next - cv::Point2f(half, half);
  cv::Point2f prev_delta;
  for (int j = 0; j < p.max_iterations; ++j) {
    const int jx = cvFloor(pt.x), jy = cvFloor(pt.y);
    if (jx < -w || jx >= to.cols || jy < -w || jy >= to.rows) return false;
    float b1 = 0.f, b2 = 0.f;
    Mismatch(to, jx, jy, pt.x - jx, pt.y - jy, w, *tp, &b1, &b2);
    const cv::Point2f delta((a12 * b2 - a22 * b1) * inv_det, (a12 * b1 - a11 * b2) * inv_det);
    pt += delta;
    *next = pt + cv::Point2f(half, half);
    if (delta.ddot(delta) <= eps2) break;
    if (j > 0 && std::abs(delta.x + prev_delta.x) < 0.01f &&
        std::abs(delta.y + prev_delta.y) < 0.01f) {
      *next -= delta * 0.5f;
      break;
    }
    prev_delta = delta;
  }
  return true;
}

}  // namespace

void TrackPoints(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to,
                 const std::vector<cv::Point2f>& from_uv, std::vector<cv::Point2f>* to_uv,
                 std::vector<uchar>* status, const KltParams& params) {
  CV_Assert(to_uv->size() == from_uv.size() && !from.empty() && !to.empty());
  CV_Assert(params.window % 2 == 1 && params.window <= KltParams::kMaxWindow);
  const int max_level = std::min(
      {params.max_level, static_cast<int>(from.size()) - 1, static_cast<int>(to.size()) - 1});
  status->assign(from_uv.size(), 1);
  Template tp(params.window);
  for (size_t i = 0; i < from_uv.size(); ++i) {
    const float top = 1.f / static_cast<float>(1 << max_level);
    cv::Point2f next = (*to_uv)[i] * top;
    for (int l = max_level; l >= 0; --l) {
      const float s = 1.f / static_cast<float>(1 << l);
      if (l < max_level) next *= 2.f;
      // A level that loses the point leaves its guess as it was; only the base level decides.
      cv::Point2f tracked = next;
      const bool ok = TrackLevel(from[l], to[l], from_uv[i] * s, &tracked, params, &tp);
      next = tracked;
      if (l == 0 && !ok) (*status)[i] = 0;
    }
    (*to_uv)[i] = next;
  }
}

}  // namespace abslam::KLT_KERNEL_NS
