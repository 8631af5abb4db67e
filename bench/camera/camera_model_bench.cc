// Per-frame cost of the camera model on top of the renderer, whole and stage by stage:
// linearising the renderer's 8-bit frame, the lens remap, the lens PSF, the exposure pass
// (vignetting, exposure x gain, shot/read noise, fixed pattern, response, quantisation), JPEG and
// the auto-exposure's metering. Input: a synthetic textured frame of the render camera's size
// (the costs do not depend on the content, except JPEG's a little).
// Run: build/bench/camera/camera_model_bench
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "sim/sensors/camera_model.h"

namespace abslam::sim {
namespace {

// The cameras of docs/camera.md's stage table: 640x480 90 deg pinhole with the chain, the same
// with radtan distortion rendered at scale 1 and at the auto scale, and a kitti-like chain at
// 1226x370.
enum Config { kPinhole = 0, kRadtan = 1, kRadtanAuto = 2, kKittiLike = 3 };

CameraModelOptions Options(int config) {
  CameraModelOptions o;
  o.enabled = true;
  o.photometric.read_noise_electrons = 3.0;
  o.photometric.prnu = 0.004;
  o.photometric.dsnu_electrons = 2.0;
  o.photometric.vignetting = {-0.2, 0.0, 0.0};
  o.auto_exposure.enabled = true;
  if (config == kRadtan || config == kRadtanAuto) {
    o.lens = LensType::kRadialTangential;
    o.distortion = {-0.28, 0.08, 0.0004, -0.0003, 0.0};
    o.render_scale = config == kRadtan ? 1.0 : 0.0;
  }
  if (config == kKittiLike) {
    o.photometric.psf_sigma_px = 0.35;
    o.photometric.full_well_electrons = 14000.0;
    o.photometric.response.gamma = 1.25;
  }
  return o;
}

PinholeCamera Output(int config) {
  return config == kKittiLike ? PinholeCamera::FromHfov(1226, 370, 81.85)
                              : PinholeCamera::FromHfov(640, 480, 90.0);
}

cv::Mat Texture(int width, int height) {
  cv::Mat noise(height, width, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, noise, cv::Size(), 1.5);
  cv::Mat out;
  cv::normalize(noise, out, 10, 240, cv::NORM_MINMAX);
  return out;
}

void BM_CameraModel(benchmark::State& state) {
  CameraModel model(Options(int(state.range(0))), Output(int(state.range(0))), 5.0, 0);
  const cv::Mat render = Texture(model.render_camera().width, model.render_camera().height);
  int64_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(model.Process(render, k++));
  state.SetLabel(std::to_string(model.render_camera().width) + "x" +
                 std::to_string(model.render_camera().height) + " render");
}
BENCHMARK(BM_CameraModel)
    ->Arg(kPinhole)
    ->Arg(kRadtan)
    ->Arg(kRadtanAuto)
    ->Arg(kKittiLike)
    ->Unit(benchmark::kMillisecond);

void BM_Linearise(benchmark::State& state) {
  CameraModel model(Options(int(state.range(0))), Output(int(state.range(0))), 5.0, 0);
  const cv::Mat render = Texture(model.render_camera().width, model.render_camera().height);
  cv::Mat linear;
  for (auto _ : state) {
    model.Linearise(render, &linear);
    benchmark::DoNotOptimize(linear.data);
  }
}
BENCHMARK(BM_Linearise)
    ->Arg(kPinhole)
    ->Arg(kRadtan)
    ->Arg(kRadtanAuto)
    ->Arg(kKittiLike)
    ->Unit(benchmark::kMillisecond);

void BM_LensRemap(benchmark::State& state) {
  const CameraModelOptions o = Options(int(state.range(0)));
  LensRemapOptions ro;
  ro.render_scale = o.render_scale;
  const LensRemap remap(LensModel::FromPinhole(Output(int(state.range(0))), o.lens, o.distortion),
                        ro);
  cv::Mat render;
  Texture(remap.render_camera().width, remap.render_camera().height).convertTo(render, CV_32F);
  cv::Mat out;
  for (auto _ : state) {
    remap.Apply(render, &out);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_LensRemap)->Arg(kRadtan)->Arg(kRadtanAuto)->Unit(benchmark::kMillisecond);

struct ChainInput {
  PhotometricChain chain;
  cv::Mat radiance;
};

ChainInput MakeChain(int config, int jpeg_quality = 0) {
  CameraModelOptions o = Options(config);
  o.photometric.jpeg_quality = jpeg_quality;
  const PinholeCamera c = Output(config);
  ChainInput in{PhotometricChain(o.photometric, c.width, c.height, c.cx, c.cy), {}};
  Texture(c.width, c.height).convertTo(in.radiance, CV_32F, 1.0 / 255);
  return in;
}

void BM_ChainPsf(benchmark::State& state) {
  const ChainInput in = MakeChain(kKittiLike);
  cv::Mat irradiance;
  for (auto _ : state) {
    in.chain.Blur(in.radiance, &irradiance);
    benchmark::DoNotOptimize(irradiance.data);
  }
}
BENCHMARK(BM_ChainPsf)->Unit(benchmark::kMillisecond);

void BM_ChainExpose(benchmark::State& state) {
  const ChainInput in = MakeChain(int(state.range(0)));
  cv::Mat out;
  int64_t k = 0;
  for (auto _ : state) {
    in.chain.Expose(in.radiance, {5.0, 1.0}, k++, 0, &out);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_ChainExpose)->Arg(kPinhole)->Arg(kKittiLike)->Unit(benchmark::kMillisecond);

void BM_ChainJpeg(benchmark::State& state) {
  const ChainInput in = MakeChain(kPinhole, 85);
  cv::Mat exposed;
  in.chain.Expose(in.radiance, {5.0, 1.0}, 0, 0, &exposed);
  for (auto _ : state) {
    cv::Mat out = exposed.clone();
    in.chain.Compress(&out);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_ChainJpeg)->Unit(benchmark::kMillisecond);

void BM_Meter(benchmark::State& state) {
  const cv::Mat frame = Texture(640, 480);
  for (auto _ : state) benchmark::DoNotOptimize(AutoExposure::Meter(frame));
}
BENCHMARK(BM_Meter)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abslam::sim

BENCHMARK_MAIN();
