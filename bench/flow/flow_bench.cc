// Cost of each step of the optical-flow path at 640x480 on one core, at the sizes a shaken run
// gives (docs/performance.md has the table and where the sizes come from): the frame's
// preparation (Gaussian filter, KLT pyramid, the phase correlation's small image), KLT forward
// and backward (the flow path's kernel, and OpenCV's for comparison), snapping, the rotation
// histogram, PnP RANSAC on the flow pairs, pose optimisation on the union, the phase
// correlation, and the seeds' KLT. Run with taskset -c 0 and --benchmark_repetitions; read the
// min under load.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <random>

#include "slam/match/flow_matcher.h"
#include "slam/match/keypoint_grid.h"
#include "slam/match/klt.h"
#include "slam/match/rotation_histogram.h"
#include "slam/optimize/pose_optimizer.h"
#include "slam/solve/pnp.h"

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

cv::Mat Shifted(const cv::Mat& a, double dx, double dy) {
  cv::Mat b;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::warpAffine(a, b, m, a.size());
  return b;
}

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// Alternating frames: every iteration pushes a new frame, as the tracker does.
void BM_PushFrame(benchmark::State& state) {
  const cv::Mat a = Texture(640, 480, 1), b = Shifted(a, 3.0, 1.0);
  abslam::FlowMatcher flow(abslam::FlowOptions{});
  bool odd = false;
  for (auto _ : state) {
    flow.PushFrame(odd ? b : a);
    odd = !odd;
  }
}
BENCHMARK(BM_PushFrame)->ComputeStatistics("min", Min)->Unit(benchmark::kMillisecond);

// A pushed frame whose pyramid, filter and small image the next Track and GlobalShift need.
void BM_PushFrameAndPrepare(benchmark::State& state) {
  const cv::Mat a = Texture(640, 480, 1), b = Shifted(a, 3.0, 1.0);
  abslam::FlowMatcher flow(abslam::FlowOptions{});
  const std::vector<abslam::FlowQuery> one = {{cv::Point2f(320, 240), cv::Point2f(320, 240)}};
  bool odd = false;
  for (auto _ : state) {
    flow.PushFrame(odd ? b : a);
    benchmark::DoNotOptimize(flow.Track(one, {}));
    odd = !odd;
  }
}
BENCHMARK(BM_PushFrameAndPrepare)->ComputeStatistics("min", Min)->Unit(benchmark::kMillisecond);

// The pieces of the frame's preparation, as FlowMatcher does them.
void BM_GaussianFilter(benchmark::State& state) {
  const cv::Mat a = Texture(640, 480, 1);
  cv::Mat out;
  for (auto _ : state) cv::GaussianBlur(a, out, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_REFLECT_101);
}
BENCHMARK(BM_GaussianFilter)->ComputeStatistics("min", Min)->Unit(benchmark::kMillisecond);

// The pyramid FlowMatcher builds (bordered levels, no derivative images) and OpenCV's with its
// Scharr derivatives, which calcOpticalFlowPyrLK needs.
void BM_KltPyramid(benchmark::State& state) {
  const cv::Mat a = Texture(640, 480, 1);
  std::vector<cv::Mat> pyramid;
  for (auto _ : state) abslam::BuildKltPyramid(a, 21, 3, &pyramid);
}
BENCHMARK(BM_KltPyramid)->ComputeStatistics("min", Min)->Unit(benchmark::kMillisecond);

void BM_OpenCvPyramid(benchmark::State& state) {
  const cv::Mat a = Texture(640, 480, 1);
  std::vector<cv::Mat> pyramid;
  for (auto _ : state) cv::buildOpticalFlowPyramid(a, pyramid, cv::Size(21, 21), 3, true);
}
BENCHMARK(BM_OpenCvPyramid)->ComputeStatistics("min", Min)->Unit(benchmark::kMillisecond);

// A textured frame and its copy shifted by (6.5, -3.2) px pushed into a FlowMatcher with
// `options`, and `n` seeded random queries inside the image: the tracking benchmarks' set-up.
struct ShiftedPair {
  abslam::FlowMatcher flow;
  cv::Mat a, b;
  std::vector<abslam::FlowQuery> queries;
  ShiftedPair(const abslam::FlowOptions& options, int n) : flow(options) {
    a = Texture(640, 480, 2);
    b = Shifted(a, 6.5, -3.2);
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

// Forward KLT, backward check and snapping together (FlowMatcher::Track), the default kernel
// (OpenCV's). 64 points is the median flow candidate count of a shaken run, 150 the seed budget.
void BM_Track(benchmark::State& state) {
  const ShiftedPair pair(abslam::FlowOptions{}, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(pair.flow.Track(pair.queries, {}));
}
BENCHMARK(BM_Track)
    ->Arg(64)
    ->Arg(150)
    ->Arg(500)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMillisecond);
// The same with the own KLT kernel (Flow.opencvKlt 0).
void BM_TrackOwnKlt(benchmark::State& state) {
  abslam::FlowOptions own;
  own.opencv_klt = false;
  const ShiftedPair pair(own, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(pair.flow.Track(pair.queries, {}));
}
BENCHMARK(BM_TrackOwnKlt)
    ->Arg(64)
    ->Arg(150)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMillisecond);
// 150 points, each with a keypoint at its true position, of which the given percentage have
// their snap confirmed (SnapConfirm) and skip the backward pass (Flow.backwardSnapped 0), with
// the own kernel; 0 % costs as BM_TrackOwnKlt/150.
void BM_TrackConfirmed(benchmark::State& state) {
  abslam::FlowOptions options;
  options.opencv_klt = false;
  options.backward_snapped = false;
  ShiftedPair pair(options, 150);
  std::vector<cv::KeyPoint> keypoints;
  for (const abslam::FlowQuery& q : pair.queries)
    keypoints.emplace_back(q.uv_prev + cv::Point2f(6.5f, -3.2f), 31.f);
  const int percent = static_cast<int>(state.range(0));
  const abslam::SnapConfirm confirmed = [percent](int query, int) { return query % 100 < percent; };
  for (auto _ : state)
    benchmark::DoNotOptimize(pair.flow.Track(pair.queries, keypoints, confirmed));
}
BENCHMARK(BM_TrackConfirmed)
    ->Arg(0)
    ->Arg(50)
    ->Arg(80)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMillisecond);

// Forward and backward KLT passes alone, with the settings FlowMatcher uses (backward: at most
// 10 iterations), on pyramids built as PushFrame builds them; `kernel`: the flow path's
// KltTrack with its code path, or OpenCV's calcOpticalFlowPyrLK on its own pyramids.
enum class Kernel { kAuto, kBase, kOpenCv, kOpenCvNoErr };
void KltPass(benchmark::State& state, bool backward, Kernel kernel) {
  const abslam::FlowOptions opt;
  const ShiftedPair pair(opt, static_cast<int>(state.range(0)));
  cv::Mat fa, fb;
  cv::GaussianBlur(pair.a, fa, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_REFLECT_101);
  cv::GaussianBlur(pair.b, fb, cv::Size(5, 5), 1.0, 1.0, cv::BORDER_REFLECT_101);
  std::vector<cv::Mat> pa, pb;
  const cv::Size win(opt.window, opt.window);
  const bool opencv = kernel == Kernel::kOpenCv || kernel == Kernel::kOpenCvNoErr;
  if (opencv) {
    cv::buildOpticalFlowPyramid(fa, pa, win, opt.pyramid_levels, true);
    cv::buildOpticalFlowPyramid(fb, pb, win, opt.pyramid_levels, true);
  } else {
    abslam::BuildKltPyramid(fa, opt.window, opt.pyramid_levels, &pa);
    abslam::BuildKltPyramid(fb, opt.window, opt.pyramid_levels, &pb);
  }
  std::vector<cv::Point2f> from, to;
  for (const auto& q : pair.queries) {
    from.push_back(backward ? q.uv_prev + cv::Point2f(6.5f, -3.2f) : q.uv_prev);
  }
  abslam::KltParams klt;
  klt.max_iterations = backward ? 10 : opt.max_iterations;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                  klt.max_iterations, opt.epsilon);
  std::vector<uchar> status;
  std::vector<float> err;
  for (auto _ : state) {
    to = from;
    if (kernel == Kernel::kOpenCv) {
      cv::calcOpticalFlowPyrLK(backward ? pb : pa, backward ? pa : pb, from, to, status, err, win,
                               opt.pyramid_levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
    } else if (kernel == Kernel::kOpenCvNoErr) {
      cv::calcOpticalFlowPyrLK(backward ? pb : pa, backward ? pa : pb, from, to, status,
                               cv::noArray(), win, opt.pyramid_levels, criteria,
                               cv::OPTFLOW_USE_INITIAL_FLOW);
    } else {
      abslam::KltTrack(
          backward ? pb : pa, backward ? pa : pb, from, &to, &status, klt,
          kernel == Kernel::kBase ? abslam::KltKernel::kBase : abslam::KltKernel::kAuto);
    }
    benchmark::DoNotOptimize(to.data());
  }
}
void BM_KltForward(benchmark::State& state) { KltPass(state, false, Kernel::kAuto); }
void BM_KltBackward(benchmark::State& state) { KltPass(state, true, Kernel::kAuto); }
void BM_KltForwardBase(benchmark::State& state) { KltPass(state, false, Kernel::kBase); }
void BM_OpenCvKltForward(benchmark::State& state) { KltPass(state, false, Kernel::kOpenCv); }
void BM_OpenCvKltBackward(benchmark::State& state) { KltPass(state, true, Kernel::kOpenCv); }
void BM_OpenCvKltForwardNoErr(benchmark::State& state) {
  KltPass(state, false, Kernel::kOpenCvNoErr);
}
void BM_OpenCvKltBackwardNoErr(benchmark::State& state) {
  KltPass(state, true, Kernel::kOpenCvNoErr);
}
BENCHMARK(BM_OpenCvKltForwardNoErr)
    ->Arg(64)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvKltBackwardNoErr)
    ->Arg(64)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KltForward)->Arg(64)->ComputeStatistics("min", Min)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KltBackward)->Arg(64)->ComputeStatistics("min", Min)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KltForwardBase)->Arg(64)->ComputeStatistics("min", Min)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvKltForward)
    ->Arg(64)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvKltBackward)
    ->Arg(64)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMicrosecond);

// Snapping: the grid over ~1000 keypoints and 64 nearest-keypoint look-ups.
void BM_Snap(benchmark::State& state) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> ux(0, 639), uy(0, 479);
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < 1000; ++i) kps.emplace_back(cv::Point2f(ux(rng), uy(rng)), 31.f);
  std::vector<cv::Point2f> tracks;
  for (int i = 0; i < 64; ++i) tracks.emplace_back(ux(rng), uy(rng));
  for (auto _ : state) {
    const abslam::KeypointGrid grid(kps, cv::Size(640, 480), 6.0f);
    int found = 0;
    for (const cv::Point2f& p : tracks) found += grid.Nearest(p, 3.0f) >= 0 ? 1 : 0;
    benchmark::DoNotOptimize(found);
  }
}
BENCHMARK(BM_Snap)->ComputeStatistics("min", Min)->Unit(benchmark::kMicrosecond);

void BM_RotationHistogram(benchmark::State& state) {
  std::mt19937 rng(6);
  std::normal_distribution<float> g(4.f, 3.f);
  std::vector<float> diffs(static_cast<size_t>(state.range(0)));
  for (float& d : diffs) d = g(rng);
  for (auto _ : state) benchmark::DoNotOptimize(abslam::RotationConsistency(diffs, 30, false));
}
BENCHMARK(BM_RotationHistogram)
    ->Arg(64)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMicrosecond);

// PnP RANSAC on n 2D-3D pairs (fx 320 at 640x480, points 4-30 m away), 20 % outliers.
void BM_PnpRansac(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::Matrix3d K;
  K << 320, 0, 319.5, 0, 320, 239.5, 0, 0, 1;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.7);
  std::vector<Eigen::Vector3d> p3;
  std::vector<Eigen::Vector2d> p2;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d uv(u01(rng) * 639, u01(rng) * 479);
    const double z = 4.0 + 26.0 * u01(rng);
    p3.emplace_back((uv.x() - 319.5) / 320 * z, (uv.y() - 239.5) / 320 * z, z);
    Eigen::Vector2d m = uv + Eigen::Vector2d(g(rng), g(rng));
    if (i % 5 == 0) m += Eigen::Vector2d(30, -20);
    p2.push_back(m);
  }
  int inliers = 0;
  for (auto _ : state) {
    const auto r = abslam::SolvePnpRansac(K, p3, p2);
    inliers = r ? static_cast<int>(r->inliers.size()) : 0;
  }
  state.counters["inliers"] = inliers;
}
BENCHMARK(BM_PnpRansac)
    ->Arg(35)
    ->Arg(64)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMicrosecond);

// Pose-only optimisation on the fused union (~60-100 observations on a shaken frame).
void BM_OptimizePoseUnion(benchmark::State& state) {
  abslam::PinholeCamera cam;
  cam.width = 640;
  cam.height = 480;
  cam.fx = cam.fy = 320;
  cam.cx = 319.5;
  cam.cy = 239.5;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.8);
  std::vector<abslam::PoseObservation> obs(static_cast<size_t>(state.range(0)));
  for (size_t i = 0; i < obs.size(); ++i) {
    const Eigen::Vector2d uv(u01(rng) * 639, u01(rng) * 479);
    const double z = 4.0 + 26.0 * u01(rng);
    obs[i].p_in_world = Eigen::Vector3d((uv.x() - 319.5) / 320 * z, (uv.y() - 239.5) / 320 * z, z);
    obs[i].uv = uv + Eigen::Vector2d(g(rng), g(rng));
    if (i % 10 == 0) obs[i].uv += Eigen::Vector2d(20, 12);
  }
  const abslam::Rigid3d start(Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX())),
                              Eigen::Vector3d(0.05, -0.02, 0.1));
  for (auto _ : state) benchmark::DoNotOptimize(abslam::OptimizePose(cam, start, obs));
}
BENCHMARK(BM_OptimizePoseUnion)
    ->Arg(100)
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMicrosecond);

// The phase correlation of two consecutive frames: one new spectrum per frame (the previous
// frame's is kept) and the inverse transform.
void BM_GlobalShift(benchmark::State& state) {
  const cv::Mat a = Texture(640, 480, 9), b = Shifted(a, 12.5, 7.0);
  abslam::FlowMatcher flow(abslam::FlowOptions{});
  flow.PushFrame(a);
  benchmark::DoNotOptimize(flow.GlobalShift());
  bool odd = true;
  for (auto _ : state) {
    state.PauseTiming();
    flow.PushFrame(odd ? b : a);
    odd = !odd;
    state.ResumeTiming();
    benchmark::DoNotOptimize(flow.GlobalShift());
  }
}
BENCHMARK(BM_GlobalShift)->ComputeStatistics("min", Min)->Unit(benchmark::kMillisecond);

// The KLT settings that set the cost: window side, pyramid levels, iteration cap. Args: points,
// window, maxLevel, iterations.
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
    ->ComputeStatistics("min", Min)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
