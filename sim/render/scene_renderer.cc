// SceneRenderer: the scene (road and placed objects), render lanes or worker processes, exposure
// blur sub-frames, the sensor model and auto exposure, and the pipelined Submit/Retrieve order.
#include "sim/render/scene_renderer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <future>
#include <memory>

#include "sim/render/appearance.h"
#include "sim/render/gl_context.h"
#include "sim/render/gl_renderer.h"
#include "sim/render/procedural.h"
#include "sim/render/render_lane.h"
#include "sim/render/render_process.h"
#include "sim/render/road_scene.h"
#include "sim/render/scene_loader.h"
#include "sim/render/sensor_encode.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

uint32_t FrameSeed(uint64_t seed, int64_t frame_index) {
  uint64_t x =
      seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(frame_index) * 0xBF58476D1CE4E5B9ull;
  x ^= x >> 31;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 29;
  return static_cast<uint32_t>(x);
}

// Mean linear luminance of an 8-bit sRGB image (every 4th pixel of every 4th row).
double MeanLinear(const cv::Mat& img) {
  static const std::array<float, 256> lut = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[i] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  double sum = 0;
  int64_t n = 0;
  const int ch = img.channels();
  for (int y = 0; y < img.rows; y += 4) {
    const uint8_t* p = img.ptr<uint8_t>(y);
    for (int x = 0; x < img.cols; x += 4, ++n) sum += lut[p[x * ch + (ch == 3 ? 1 : 0)]];
  }
  return n > 0 ? sum / double(n) : 0.0;
}

// Largest image displacement (pixels) between two poses of points 2 m in front of the first
// camera, over a 3 x 3 grid of pixels: a bound on the blur length of nearby ground.
double ImageMotionPx(const PinholeCamera& cam, const Rigid3d& a, const Rigid3d& b) {
  const Rigid3d b_from_a = b.Inverse() * a;
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector2d uv(cam.width * (0.1 + 0.4 * i), cam.height * (0.1 + 0.4 * j));
      const Eigen::Vector3d p_in_b = b_from_a * (2.0 * cam.Unproject(uv));
      if (p_in_b.z() < 0.1) return 1e9;
      worst = std::max(worst, (cam.ProjectUnchecked(p_in_b) - uv).norm());
    }
  }
  return worst;
}

// Evenly thinned poses so that consecutive ones are at most max_step_px apart in the image.
std::vector<Rigid3d> AdaptSubframes(const std::vector<Rigid3d>& poses, const PinholeCamera& cam,
                                    double max_step_px) {
  const size_t n = poses.size();
  if (n <= 2 || max_step_px <= 0) return poses;
  const double motion = ImageMotionPx(cam, poses.front(), poses.back());
  const size_t k =
      std::clamp<size_t>(static_cast<size_t>(std::ceil(motion / max_step_px)) + 1, 1, n);
  if (k >= n) return poses;
  std::vector<Rigid3d> out;
  for (size_t i = 0; i < k; ++i) {
    out.push_back(poses[static_cast<size_t>(std::lround((i + 0.5) * n / k - 0.5))]);
  }
  return out;
}

}  // namespace

void RendererOptions::Check() const {
  Require(camera.width > 0 && camera.height > 0 && camera.width <= 8192 && camera.height <= 8192,
          "camera: width and height must be in 1..8192");
  Require(camera.fx > 0 && camera.fy > 0, "camera: fx and fy must be positive");
  Require(time_of_day == "day" || time_of_day == "night",
          "conditions.time: expected day | night, got '" + time_of_day + "'");
  Require(weather == "clear" || weather == "rain" || weather == "snow",
          "conditions.weather: expected clear | rain | snow, got '" + weather + "'");
  Require(noise_sigma >= 0 && noise_sigma <= 50, "camera.noise_sigma: expected 0..50");
  Require(fps > 0, "camera.fps: expected > 0");
  Require(max_subframe_step_px >= 0, "max_subframe_step_px: expected >= 0");
  Require(blur == "render" || blur == "reproject",
          "blur: expected render | reproject, got '" + blur + "'");
  Require(!scene.empty(), "scene: expected a scene name (or 'none')");
  Require(render_processes >= 0 && render_processes <= 16, "render_processes: expected 0..16");
}

struct SceneRenderer::Impl {
  Appearance appearance;
  // kLanes GL renderers on threads of their own (render_lane.h). Lane 0 serves the synchronous
  // calls; pipelined exposures go round the lanes. The lanes start at once and make their
  // contexts while the scene is built; each uploads it when it is ready (`ready`). The other
  // lanes start with lane 0 when the options say frames will be pipelined, else on the first
  // SubmitExposure. (A third lane gains nothing on two cores: docs/simulator.md.)
  std::unique_ptr<RenderLane> lanes[kLanes];
  struct LaneScene {
    std::shared_ptr<const PreparedScene> scene;  // GlRenderer::Prepare, once for both lanes
    std::vector<PointLight> lamps;
  };
  std::shared_future<LaneScene> ready;  // kept until lane 1 has started
  int next_lane = 0;
  // Worker processes for pipelined grey frames (RendererOptions::render_processes); the lanes
  // then start only if a synchronous call needs lane 0.
  std::unique_ptr<RenderProcesses> processes;
  int next_worker = 0;
  float ae_gain = -1.f;  // auto exposure state, < 0 before the first frame
  struct Queued {
    int64_t frame_index = 0;
    std::future<cv::Mat> image;  // grey: linear luminance; colour: the finished image
    bool linear = false;
    int worker = -1;  // >= 0: the image comes from that worker process instead
  };
  std::deque<Queued> queued;  // submitted, not yet retrieved (oldest first)
  double sensor_s = 0.0;      // CPU sensor model of pipelined exposures
  RenderTimings timings;      // sum over the lanes, refreshed by SceneRenderer::timings()

  std::unique_ptr<RenderLane> MakeLane(const RendererOptions& o) const {
    OffscreenContext::MarkWillCreate();  // at once: the lane's thread makes it later
    return std::make_unique<RenderLane>(
        [camera = o.camera, grey = o.grey, ready = ready, appearance = appearance] {
          auto gl = std::make_unique<GlRenderer>(camera, grey);
          const LaneScene& in = ready.get();  // rethrows a failed scene build
          gl->Upload(*in.scene);
          gl->SetAppearance(appearance);
          if (appearance.street_lamps) gl->SetLamps(in.lamps);
          return gl;
        });
  }
  // Runs fn on lane 0 and waits for it.
  template <typename T>
  T OnLane0(std::function<T(GlRenderer&)> fn, const RendererOptions& o) {
    if (!lanes[0]) lanes[0] = MakeLane(o);  // with worker processes: made when first needed
    return lanes[0]->Run<T>(std::move(fn)).get();
  }
};

SceneRenderer::SceneRenderer(const RendererOptions& options, const RoadGeometry& road)
    : SceneRenderer(options, nullptr, &road) {}

SceneRenderer::SceneRenderer(const RendererOptions& options,
                             const std::function<RoadGeometry()>& build_road)
    : SceneRenderer(options, build_road, nullptr) {}

SceneRenderer::SceneRenderer(const RendererOptions& options,
                             const std::function<RoadGeometry()>& build_road,
                             const RoadGeometry* given_road)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  Impl& d = *impl_;
  d.appearance = AppearanceFor(options_.time_of_day, options_.weather, options_.seed);
  d.appearance.sun_shadows = options_.shadows;
  // The sensor's noise table (~50 ms: a million Box-Muller values), beside the scene build;
  // render workers forked below then inherit it instead of each computing their own.
  std::future<void> noise_table = std::async(std::launch::async, [] { NoiseTable(); });
  std::promise<Impl::LaneScene> ready;
  bool ready_set = false;  // a later failure must not set the promise a second time
  d.ready = ready.get_future().share();
  const bool use_processes = options_.pipelined && options_.grey && options_.render_processes > 0 &&
                             RenderProcesses::CanFork();
  if (!use_processes) {
    d.lanes[0] = d.MakeLane(options_);
    if (options_.pipelined) {
      for (int i = 1; i < kLanes; ++i) d.lanes[i] = d.MakeLane(options_);
    }
  }
  RoadGeometry built_road;  // outlives the loading thread below
  std::promise<const RoadGeometry*> road_promise;
  std::shared_future<const RoadGeometry*> road_ready = road_promise.get_future().share();
  try {
    // The scene's objects load on a thread of their own meanwhile: the mesh files (assimp)
    // at once, the placement along the road when the road geometry is there.
    std::future<PlacedScene> placed;
    if (options_.scene != "none") {
      placed = std::async(std::launch::async, [&] {
        return LoadAndPlaceScene(
            options_.scenes_root / options_.scene,
            [road_ready]() -> const RoadGeometry& { return *road_ready.get(); }, d.appearance,
            options_.seed);
      });
    }
    try {
      if (given_road == nullptr) built_road = build_road();
      road_promise.set_value(given_road != nullptr ? given_road : &built_road);
    } catch (...) {
      road_promise.set_exception(std::current_exception());  // the loading thread stops too
      throw;
    }
    const RoadGeometry& road = *road_ready.get();
    SceneGeometry scene = RoadScene(road, options_.seed);
    Impl::LaneScene in;
    if (placed.valid()) {
      PlacedScene objects = placed.get();
      AppendGeometry(objects.geometry, scene);
      in.lamps = std::move(objects.lamps);
    }
    AppendGeometry(options_.extra_geometry, scene);
    in.scene = GlRenderer::Prepare(scene, options_.grey);
    spdlog::info("render: scene '{}' ({} / {}), {} triangles, {} textures", options_.scene,
                 options_.time_of_day, options_.weather, GlRenderer::TriangleCount(*in.scene),
                 scene.textures.size());
    RenderProcesses::Setup setup{options_.camera, in.scene, d.appearance, in.lamps};
    ready.set_value(std::move(in));
    ready_set = true;
    noise_table.get();
    if (use_processes) {
      // Forked once the scene is prepared: each worker starts with it in its memory.
      const int workers = options_.render_processes;
      try {
        d.processes = std::make_unique<RenderProcesses>(setup, workers,
                                                        (kMaxInFlight + workers - 1) / workers);
      } catch (const std::runtime_error& e) {
        spdlog::warn("render: {}; rendering on threads instead", e.what());
        d.lanes[0] = d.MakeLane(options_);
        for (int i = 1; i < kLanes; ++i) d.lanes[i] = d.MakeLane(options_);
      }
    }
  } catch (...) {
    if (!ready_set) ready.set_exception(std::current_exception());  // the lanes stop with it
    throw;
  }
  if (d.lanes[1]) d.ready = {};
}

SceneRenderer::~SceneRenderer() = default;

cv::Mat SceneRenderer::RenderExposure(const std::vector<Rigid3d>& world_from_cam_subframes,
                                      int64_t frame_index) {
  Require(!world_from_cam_subframes.empty(), "RenderExposure: no sub-frame poses");
  return RenderBands({world_from_cam_subframes}, frame_index);
}

cv::Mat SceneRenderer::RenderRollingShutter(
    const std::vector<std::vector<Rigid3d>>& world_from_cam_per_band, int64_t frame_index) {
  Require(!world_from_cam_per_band.empty(), "RenderRollingShutter: no row bands");
  Require(static_cast<int>(world_from_cam_per_band.size()) <= options_.camera.height,
          "RenderRollingShutter: more bands than rows");
  for (const auto& band : world_from_cam_per_band) {
    Require(!band.empty(), "RenderRollingShutter: a row band without poses");
  }
  return RenderBands(world_from_cam_per_band, frame_index);
}

std::vector<std::vector<Rigid3d>> SceneRenderer::PrepareBands(
    const std::vector<std::vector<Rigid3d>>& bands, double time_s) {
  Impl& d = *impl_;
  if (d.appearance.exposure.auto_exposure && d.ae_gain <= 0.f) {
    // Like a real camera, the gain comes from the frames before; the first frame is metered.
    const std::vector<Rigid3d>& mid = bands[bands.size() / 2];
    const Rigid3d& pose = mid[mid.size() / 2];
    const float mean = d.processes ? d.processes->Meter(pose, time_s)
                                   : d.OnLane0<float>(
                                         [&](GlRenderer& gl) {
                                           gl.RenderLinear({pose}, time_s);
                                           return gl.MeanLuminance();
                                         },
                                         options_);
    d.ae_gain = std::clamp(d.appearance.exposure.target_mean / std::max(mean, 1e-6f), 0.5f,
                           d.appearance.exposure.max_gain);
  }
  std::vector<std::vector<Rigid3d>> thinned;
  last_subframes_ = 0;
  for (const auto& band : bands) {
    thinned.push_back(AdaptSubframes(band, options_.camera, options_.max_subframe_step_px));
    last_subframes_ = std::max(last_subframes_, static_cast<int>(thinned.back().size()));
  }
  return thinned;
}

SensorSettings SceneRenderer::SensorFor(int64_t frame_index) {
  const Impl& d = *impl_;
  const Appearance& a = d.appearance;
  SensorSettings s;
  s.gain = a.exposure.auto_exposure ? d.ae_gain : a.lighting.sky.exposure_gain;
  last_gain_ = s.gain;
  s.contrast = a.weather.contrast;
  s.contrast_mean = 0.5f * a.exposure.target_mean;
  s.vignetting = options_.vignetting ? a.exposure.vignetting : 0.f;
  s.full_well_electrons = options_.shot_noise ? a.exposure.full_well_electrons : 0.f;
  s.read_sigma = static_cast<float>(options_.noise_sigma);
  s.seed = FrameSeed(options_.seed, frame_index);
  return s;
}

void SceneRenderer::UpdateAutoExposure(const cv::Mat& img, const SensorSettings& s) {
  Impl& d = *impl_;
  const Appearance& a = d.appearance;
  if (!a.exposure.auto_exposure) return;
  const double mean = MeanLinear(img) / s.gain;
  const float proposed =
      std::clamp(a.exposure.target_mean / std::max(static_cast<float>(mean), 1e-6f), 0.5f,
                 a.exposure.max_gain);
  d.ae_gain = std::sqrt(d.ae_gain * proposed);  // half a step in log gain per frame
}

cv::Mat SceneRenderer::RenderBands(const std::vector<std::vector<Rigid3d>>& bands,
                                   int64_t frame_index) {
  Impl& d = *impl_;
  // Colour frames in the queue are finished images (SubmitExposure renders them at once).
  Require(d.queued.empty() || !options_.grey, "RenderExposure: pipelined exposures in flight");
  const double time_s = static_cast<double>(frame_index) / options_.fps;
  const std::vector<std::vector<Rigid3d>> thinned = PrepareBands(bands, time_s);
  const SensorSettings s = SensorFor(frame_index);
  const bool reproject = options_.blur == "reproject";
  cv::Mat img = d.OnLane0<cv::Mat>(
      [&](GlRenderer& gl) { return gl.RenderRows(thinned, time_s, s, reproject); }, options_);
  UpdateAutoExposure(img, s);
  return img;
}

void SceneRenderer::SubmitExposure(const std::vector<Rigid3d>& world_from_cam_subframes,
                                   int64_t frame_index) {
  Impl& d = *impl_;
  Require(!world_from_cam_subframes.empty(), "SubmitExposure: no sub-frame poses");
  Require(static_cast<int>(d.queued.size()) < kMaxInFlight,
          "SubmitExposure: too many frames in flight");
  Impl::Queued q;
  q.frame_index = frame_index;
  if (!options_.grey) {  // the GLSL sensor needs the gain while drawing: render now
    std::promise<cv::Mat> done;
    done.set_value(RenderBands({world_from_cam_subframes}, frame_index));
    q.image = done.get_future();
  } else {
    const double time_s = static_cast<double>(frame_index) / options_.fps;
    std::vector<std::vector<Rigid3d>> bands = PrepareBands({world_from_cam_subframes}, time_s);
    const bool reproject = options_.blur == "reproject";
    if (d.processes) {
      q.worker = d.next_worker;
      d.processes->Submit(q.worker, bands, time_s, reproject);
      d.next_worker = (d.next_worker + 1) % d.processes->workers();
      q.linear = true;
      d.queued.push_back(std::move(q));
      return;
    }
    if (!d.lanes[0]) d.lanes[0] = d.MakeLane(options_);
    if (!d.lanes[1]) {
      for (int i = 1; i < kLanes; ++i) d.lanes[i] = d.MakeLane(options_);
      d.ready = {};
    }
    q.image = d.lanes[d.next_lane]->Run<cv::Mat>(
        [bands = std::move(bands), time_s, reproject](GlRenderer& gl) {
          return gl.RenderRowsLinear(bands, time_s, reproject);
        });
    q.linear = true;
    d.next_lane = (d.next_lane + 1) % kLanes;
  }
  d.queued.push_back(std::move(q));
}

cv::Mat SceneRenderer::RetrieveExposure() {
  Impl& d = *impl_;
  Require(!d.queued.empty(), "RetrieveExposure: no frame in flight");
  Impl::Queued q = std::move(d.queued.front());
  d.queued.pop_front();
  cv::Mat result = q.worker >= 0 ? d.processes->Retrieve(q.worker) : q.image.get();
  if (!q.linear) return result;
  const auto t0 = std::chrono::steady_clock::now();
  const SensorSettings s = SensorFor(q.frame_index);
  cv::Mat img = EncodeSensorGrey(result, s, options_.camera.cx, options_.camera.cy);
  d.sensor_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  UpdateAutoExposure(img, s);
  return img;
}

int SceneRenderer::exposures_in_flight() const { return static_cast<int>(impl_->queued.size()); }

const RenderTimings& SceneRenderer::timings() const {
  Impl& d = *impl_;
  d.timings = d.processes ? d.processes->timings() : RenderTimings{};
  for (const auto& lane : d.lanes) {
    if (lane) d.timings += lane->timings();
  }
  d.timings.sensor_s += d.sensor_s;
  return d.timings;
}

int SceneRenderer::render_processes() const {
  return impl_->processes ? impl_->processes->workers() : 0;
}

double SceneRenderer::render_processes_cpu_seconds() const {
  return impl_->processes ? impl_->processes->cpu_seconds() : 0.0;
}

double SceneRenderer::exposure_factor() const { return impl_->appearance.exposure.exposure_factor; }

cv::Mat SceneRenderer::RenderDepth(const Rigid3d& world_from_cam) {
  Require(impl_->queued.empty() || !options_.grey, "RenderDepth: pipelined exposures in flight");
  return impl_->OnLane0<cv::Mat>([&](GlRenderer& gl) { return gl.RenderDepth(world_from_cam); },
                                 options_);
}

cv::Mat SceneRenderer::RenderLinear(const std::vector<Rigid3d>& world_from_cam_subframes,
                                    int64_t frame_index) {
  Require(impl_->queued.empty() || !options_.grey, "RenderLinear: pipelined exposures in flight");
  const double time_s = static_cast<double>(frame_index) / options_.fps;
  return impl_->OnLane0<cv::Mat>(
      [&](GlRenderer& gl) {
        gl.RenderLinear(world_from_cam_subframes, time_s);
        return gl.ReadLinear();
      },
      options_);
}

}  // namespace abslam::sim
