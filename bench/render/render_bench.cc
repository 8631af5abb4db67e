// Renderer timings at 640x480: one sub-frame (no blur), an 8-sub-frame blurred exposure, and
// depth, on the synthetic road with the given scene. Run from the source tree:
//   build-<you>/bench/render/render_bench   (scenes are read from ABSLAM_SOURCE_DIR/scenes)
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <cstdlib>
#include <map>
#include <memory>

#include "sim/render/scene_renderer.h"
#include "sim/render/synthetic_road.h"

namespace abslam::sim {
namespace {

const char* kScenes[] = {"none", "town", "campus"};
const char* kTimes[] = {"day", "night"};
const char* kWeathers[] = {"clear", "rain", "snow"};

Rigid3d Pose(double x) {
  Eigen::Matrix3d world_from_level;
  world_from_level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d pitch =
      Eigen::AngleAxisd(5.0 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Rigid3d(Eigen::Matrix3d(world_from_level * pitch), Eigen::Vector3d(x, 1.75, 1.6));
}

SceneRenderer& Renderer(int scene, int time, int weather, int reproject = 0) {
  static std::map<int, std::unique_ptr<SceneRenderer>> cache;
  const int key = reproject * 1000 + scene * 100 + time * 10 + weather;
  auto it = cache.find(key);
  if (it == cache.end()) {
    spdlog::set_level(spdlog::level::warn);
    RendererOptions o;
    // ABSLAM_BENCH_SCALE=2 renders at half resolution (fragment- vs geometry-bound check).
    const int scale =
        std::getenv("ABSLAM_BENCH_SCALE") ? std::atoi(std::getenv("ABSLAM_BENCH_SCALE")) : 1;
    o.camera = PinholeCamera::FromHfov(640 / scale, 480 / scale, 90.0);
    o.scenes_root = ABSLAM_SOURCE_DIR "/scenes";
    o.scene = kScenes[scene];
    o.time_of_day = kTimes[time];
    o.weather = kWeathers[weather];
    o.blur = reproject ? "reproject" : "render";
    const RoadGeometry road = MakeSyntheticRoad({{-50.0, 0.0}, {600.0, 0.0}, {800.0, 150.0}});
    it = cache.emplace(key, std::make_unique<SceneRenderer>(o, road)).first;
  }
  return *it->second;
}

// CPU seconds of the whole process (all llvmpipe threads): independent of other load.
double ProcessCpuS() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Args: scene, time, weather, sub-frames, blur method (0 render, 1 reproject).
void BM_Exposure(benchmark::State& state) {
  SceneRenderer& r =
      Renderer(int(state.range(0)), int(state.range(1)), int(state.range(2)), int(state.range(4)));
  const int n = int(state.range(3));
  double x = 20.0;
  int64_t frame = 0;
  r.RenderExposure({Pose(x)}, 0);  // warm-up: llvmpipe compiles shader variants lazily
  const double cpu0 = ProcessCpuS();
  for (auto _ : state) {
    std::vector<Rigid3d> poses;
    // 10 m/s over an 8 ms exposure.
    for (int k = 0; k < n; ++k) poses.push_back(Pose(x + (n > 1 ? 0.08 * k / (n - 1) : 0.0)));
    cv::Mat img = r.RenderExposure(poses, frame++);
    benchmark::DoNotOptimize(img.data);
    x += 0.33;  // 10 m/s at 30 fps
    if (x > 500) x = 20.0;
  }
  const double cpu_ms = (ProcessCpuS() - cpu0) * 1e3 / double(state.iterations());
  state.counters["cpu_ms_frame"] = cpu_ms;
  state.counters["cpu_ms_sub"] = cpu_ms / std::max(1, r.last_subframes());
  state.counters["subframes"] = r.last_subframes();
  state.SetLabel(std::string(kScenes[state.range(0)]) + "/" + kTimes[state.range(1)] + "/" +
                 kWeathers[state.range(2)] + "/" + std::to_string(n) + "sub" +
                 (state.range(4) ? "/reproject" : ""));
}

// The generator's path: frames pipelined over the two render lanes (SubmitExposure /
// RetrieveExposure, SceneRenderer::kMaxInFlight in flight). Args: scene, sub-frames.
void BM_Pipelined(benchmark::State& state) {
  SceneRenderer& r = Renderer(int(state.range(0)), 0, 0, 1);
  const int n = int(state.range(1));
  double x = 20.0;
  int64_t frame = 0;
  r.RenderExposure({Pose(x)}, 0);
  const double cpu0 = ProcessCpuS();
  for (auto _ : state) {
    std::vector<Rigid3d> poses;
    for (int k = 0; k < n; ++k) poses.push_back(Pose(x + (n > 1 ? 0.08 * k / (n - 1) : 0.0)));
    r.SubmitExposure(poses, frame++);
    if (r.exposures_in_flight() == SceneRenderer::kMaxInFlight) {
      cv::Mat img = r.RetrieveExposure();
      benchmark::DoNotOptimize(img.data);
    }
    x += 0.33;
    if (x > 500) x = 20.0;
  }
  while (r.exposures_in_flight() > 0) r.RetrieveExposure();
  state.counters["cpu_ms_frame"] = (ProcessCpuS() - cpu0) * 1e3 / double(state.iterations());
  state.SetLabel(std::string(kScenes[state.range(0)]) + "/day/clear/" + std::to_string(n) +
                 "sub/pipelined");
}

void BM_Depth(benchmark::State& state) {
  SceneRenderer& r = Renderer(int(state.range(0)), 0, 0);
  double x = 20.0;
  r.RenderDepth(Pose(x));
  const double cpu0 = ProcessCpuS();
  for (auto _ : state) {
    cv::Mat d = r.RenderDepth(Pose(x));
    benchmark::DoNotOptimize(d.data);
    x += 0.33;
    if (x > 500) x = 20.0;
  }
  state.counters["cpu_ms_frame"] = (ProcessCpuS() - cpu0) * 1e3 / double(state.iterations());
  state.SetLabel(kScenes[state.range(0)]);
}

BENCHMARK(BM_Exposure)
    ->ArgsProduct({{0, 1, 2}, {0}, {0}, {1, 8}, {0}})
    ->ArgsProduct({{1}, {0, 1}, {0, 1, 2}, {1, 8}, {0}})
    ->ArgsProduct({{1, 2}, {0, 1}, {0}, {8}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Pipelined)
    ->ArgsProduct({{1, 2}, {1, 8}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Depth)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace abslam::sim

BENCHMARK_MAIN();
