// Place index cost on a map of 500 keyframes x 1000 ORB descriptors: one query (a keyframe's
// descriptors against the whole index) and one insertion. The keyframes see overlapping
// windows of shared landmarks with per-view bit noise, as keyframes along a route do.
#include <benchmark/benchmark.h>

#include <random>

#include "slam/place/place_index.h"

namespace {

using abslam::place::PlaceIndex;

constexpr int kKeyframes = 500, kPerKeyframe = 1000, kStride = 100;

cv::Mat NoisyWindow(const cv::Mat& landmarks, int k, std::mt19937_64* rng) {
  cv::Mat out(kPerKeyframe, 32, CV_8U);
  for (int i = 0; i < kPerKeyframe; ++i) {
    landmarks.row((k * kStride + i) % landmarks.rows).copyTo(out.row(i));
    for (int f = 0; f < 12; ++f) {
      const int bit = static_cast<int>((*rng)() % 256);
      out.at<uint8_t>(i, bit / 8) ^= static_cast<uint8_t>(1u << (bit % 8));
    }
  }
  return out;
}

struct Fixture {
  Fixture() : rng(3), landmarks(kKeyframes * kStride + kPerKeyframe, 32, CV_8U) {
    cv::randu(landmarks, 0, 256);
    for (int k = 0; k < kKeyframes; ++k)
      index.Add({0, uint64_t(k)}, NoisyWindow(landmarks, k, &rng));
  }
  std::mt19937_64 rng;
  cv::Mat landmarks;
  PlaceIndex index;
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

void BM_PlaceQuery500(benchmark::State& state) {
  Fixture& f = Shared();
  const cv::Mat q = NoisyWindow(f.landmarks, 250, &f.rng);
  for (auto _ : state) benchmark::DoNotOptimize(f.index.Query(q, 6));
}
BENCHMARK(BM_PlaceQuery500)->Unit(benchmark::kMillisecond);

void BM_PlaceInsert(benchmark::State& state) {
  Fixture& f = Shared();
  const cv::Mat d = NoisyWindow(f.landmarks, 123, &f.rng);
  uint64_t id = 100000;
  for (auto _ : state) {
    f.index.Add({1, id}, d);
    state.PauseTiming();
    f.index.Remove({1, id});
    ++id;
    state.ResumeTiming();
  }
}
BENCHMARK(BM_PlaceInsert)->Unit(benchmark::kMillisecond);

}  // namespace
