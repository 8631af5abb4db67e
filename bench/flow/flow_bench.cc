// Cost of the optical-flow path per frame: filtering + pyramid of one image, and tracking N
// points with the forward-backward check, at 640x480.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>

#include "slam/match/flow_matcher.h"

namespace {

cv::Mat Texture(int w, int h, uint32_t seed) {
  cv::Mat noise(h, w, CV_8U);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::Mat out;
  cv::GaussianBlur(noise, out, cv::Size(0, 0), 2.0);
  cv::normalize(out, out, 0, 255, cv::NORM_MINMAX);
  return out;
}

void BM_PushFrame(benchmark::State& state) {
  const cv::Mat img = Texture(640, 480, 1);
  abslam::FlowMatcher flow(abslam::FlowOptions{});
  for (auto _ : state) flow.PushFrame(img);
}
BENCHMARK(BM_PushFrame)->Unit(benchmark::kMillisecond);

// A textured frame and its copy shifted by (6.5, -3.2) px pushed into a FlowMatcher with
// `options`, and `n` seeded random queries inside the image: the tracking benchmarks' set-up.
struct ShiftedPair {
  abslam::FlowMatcher flow;
  std::vector<abslam::FlowQuery> queries;
  ShiftedPair(const abslam::FlowOptions& options, int n) : flow(options) {
    const cv::Mat a = Texture(640, 480, 2);
    cv::Mat b;
    const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 6.5, 0, 1, -3.2);
    cv::warpAffine(a, b, m, a.size());
    flow.PushFrame(a);
    flow.PushFrame(b);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> ux(30, 610), uy(30, 450);
    for (int i = 0; i < n; ++i) {
      const cv::Point2f p(ux(rng), uy(rng));
      queries.push_back({p, p});
    }
  }
};

void BM_Track(benchmark::State& state) {
  const ShiftedPair pair(abslam::FlowOptions{}, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(pair.flow.Track(pair.queries, {}));
}
BENCHMARK(BM_Track)->Arg(250)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);

// The KLT settings that set the cost: window side, pyramid levels, iteration cap. Args: points,
// window, maxLevel, iterations. Run with --benchmark_repetitions and read the min under load.
void BM_TrackSettings(benchmark::State& state) {
  abslam::FlowOptions opt;
  opt.window = static_cast<int>(state.range(1));
  opt.pyramid_levels = static_cast<int>(state.range(2));
  opt.max_iterations = static_cast<int>(state.range(3));
  const ShiftedPair pair(opt, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(pair.flow.Track(pair.queries, {}));
}
BENCHMARK(BM_TrackSettings)
    ->Args({500, 21, 3, 30})
    ->Args({500, 21, 2, 30})
    ->Args({500, 15, 3, 30})
    ->Args({500, 21, 3, 10})
    ->Args({500, 17, 2, 10})
    ->ComputeStatistics("min",
                        [](const std::vector<double>& v) {
                          return *std::min_element(v.begin(), v.end());
                        })
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
