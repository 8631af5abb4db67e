// Per-frame costs after rendering, on a rendered 640x480 town frame: the CPU sensor model
// (linear -> 8 bit), PNG encoding (own encoder per filter, and OpenCV/libpng as the writer
// used before) and SHA-256 of the file. Run: build-<you>/bench/render/encode_bench
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <opencv2/imgcodecs.hpp>

#include "sim/render/scene_renderer.h"
#include "sim/render/sensor_encode.h"
#include "sim/render/synthetic_road.h"
#include "sim/writer/png_encoder.h"
#include "sim/writer/sha256.h"

namespace abslam::sim {
namespace {

// One rendered frame (grey, with sensor noise) and its linear radiance.
struct Frame {
  cv::Mat grey, linear;
};

const Frame& TownFrame() {
  static const Frame frame = [] {
    spdlog::set_level(spdlog::level::warn);
    RendererOptions o;
    o.camera = PinholeCamera::FromHfov(640, 480, 90.0);
    o.scenes_root = ABSLAM_SOURCE_DIR "/scenes";
    o.scene = "town";
    SceneRenderer r(o, MakeSyntheticRoad({{-50.0, 0.0}, {600.0, 0.0}}));
    Eigen::Matrix3d world_from_level;
    world_from_level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    const Rigid3d pose(world_from_level, Eigen::Vector3d(40.0, 1.75, 1.6));
    Frame f;
    f.grey = r.RenderExposure({pose}, 0);
    cv::Mat rgb = r.RenderLinear({pose}, 0);
    cv::extractChannel(rgb, f.linear, 0);
    return f;
  }();
  return frame;
}

void BM_SensorEncodeGrey(benchmark::State& state) {
  const Frame& f = TownFrame();
  SensorSettings s;
  s.gain = 0.55f;
  s.vignetting = 0.3f;
  s.full_well_electrons = 8000.f;
  s.read_sigma = 1.0f;
  for (auto _ : state) {
    cv::Mat out = EncodeSensorGrey(f.linear, s, 319.5, 239.5);
    benchmark::DoNotOptimize(out.data);
    ++s.seed;
  }
}

void BM_EncodePng(benchmark::State& state) {
  const Frame& f = TownFrame();
  PngOptions o;
  o.filter = static_cast<PngFilter>(state.range(0));
  size_t bytes = 0;
  for (auto _ : state) {
    std::vector<uint8_t> png = EncodePng(f.grey, o);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["kB"] = double(bytes) / 1024.0;
  const char* names[] = {"none", "sub", "up", "average", "paeth"};
  state.SetLabel(names[state.range(0)]);
}

void BM_EncodePngOpenCv(benchmark::State& state) {
  const Frame& f = TownFrame();
  size_t bytes = 0;
  for (auto _ : state) {
    std::vector<uchar> png;
    cv::imencode(".png", f.grey, png,
                 {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                  cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY});
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["kB"] = double(bytes) / 1024.0;
}

void BM_Sha256(benchmark::State& state) {
  const std::vector<uint8_t> png = EncodePng(TownFrame().grey);
  for (auto _ : state) benchmark::DoNotOptimize(Sha256Hex(png.data(), png.size()));
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(png.size()));
}

BENCHMARK(BM_SensorEncodeGrey)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EncodePng)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EncodePngOpenCv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sha256)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace abslam::sim

BENCHMARK_MAIN();
