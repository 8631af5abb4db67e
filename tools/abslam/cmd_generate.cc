// abslam generate SCENARIO.yaml -o SEQ_DIR: scenario -> road -> physics -> sensors -> render ->
// writer (SPEC.md sections 1-3). Simulation and rendering run on this thread; PNG encoding on
// the writer's thread behind a bounded queue. SIGINT/SIGTERM remove the partial output.
// Frames are pipelined: up to SceneRenderer::kMaxInFlight frames are queued to the renderer's
// two worker processes (--render-processes; or its two render lanes, threads, with 0) before
// the oldest is read back, so that simulation, rendering, sensor model and encoding overlap (not
// with --depth or a rolling shutter: those render one frame at a time). Set-up overlaps too:
// the renderer's scene is built on a thread of its own while the vehicle is set up.
// camera.rolling_shutter_ms > 0: rows are read out top to bottom over that time; the frame
// timestamp and its ground-truth pose are those of the middle row.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include "sim/physics/vehicle_sim.h"
#include "sim/road/road.h"
#include "sim/scenario/scenario.h"
#include "sim/sensors/sensors.h"
#include "sim/writer/sequence_writer.h"
#include "slam/util/error.h"
#include "tools/abslam/command.h"
#ifdef ABSLAM_HAVE_SIM_RENDER
#include "sim/render/contact_sheet.h"
#include "sim/render/scene_renderer.h"
#endif

namespace abslam::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::atomic<int> g_signal{0};
extern "C" void OnGenerateSignal(int sig) { g_signal.store(sig); }

struct GenerateArgs {
  std::string scenario;
  std::string out;
  std::optional<double> shake, duration;
  std::optional<uint64_t> seed;
  bool quiet = false, force = false, depth = false, placeholder = false;
  std::string scenes_root;
  std::string blur = "reproject";  // exposure blur method (sim/render/scene_renderer.h)
  std::optional<double> max_subframe_step_px;
  // sim::RendererOptions::render_processes. The fork happens while other threads of this
  // process run (the vehicle's set-up): glibc keeps malloc and stdio consistent across it, but
  // GCC 12's AddressSanitizer runtime has no fork handler (its allocator lock could be held by
  // another thread), so sanitizer builds render on threads unless told otherwise.
#if defined(__SANITIZE_ADDRESS__)
  int render_processes = 0;
#else
  int render_processes = 2;
#endif
  std::string preview;  // contact sheet PNG, written beside the sequence (not inside: the manifest
                        // covers the folder)
};

struct StageTimes {
  double scene_s = 0.0, blur_s = 0.0, sensor_s = 0.0;
  int64_t subframes = 0, triangles = 0;
};

// CPU seconds of this process's threads whose name starts with `prefix` (llvmpipe's
// rasteriser threads are "llvmpipe-N"), from /proc; 0 where /proc is not available.
double ThreadsCpuSeconds(const std::string& prefix) {
  std::error_code ec;
  double ticks = 0.0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream in(task.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    const size_t open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    if (line.compare(open + 1, prefix.size(), prefix) != 0) continue;
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    double utime = 0.0, stime = 0.0;
    for (int i = 0; i < 13 && rest >> field; ++i) {  // fields 3..15 of proc(5)
      if (i == 11) utime = std::atof(field.c_str());
      if (i == 12) stime = std::atof(field.c_str());
    }
    ticks += utime + stime;
  }
  return ticks / double(sysconf(_SC_CLK_TCK));
}

// Where the images come from: the OSMesa scene renderer, or flat placeholders (tests of the
// non-visual outputs, builds without sim_render).
class ImageSource {
 public:
  // pipelined: frames will come through Submit/Retrieve.
  // road: the road's meshes (sim::Road::BuildGeometry), built on another thread.
  ImageSource(const sim::Scenario& s, const PinholeCamera& camera,
              const std::shared_future<sim::RoadGeometry>& road, const GenerateArgs& args,
              bool pipelined)
      : camera_(camera) {
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (!args.placeholder) {
      sim::RendererOptions o;
      o.camera = camera;
      o.scenes_root = args.scenes_root;
      o.scene = s.scene;
      o.time_of_day = s.time_of_day;
      o.weather = s.weather;
      o.noise_sigma = s.camera.noise_sigma;
      o.seed = s.seed;
      o.grey = true;
      o.fps = s.camera.fps;
      o.blur = args.blur;
      if (args.max_subframe_step_px) o.max_subframe_step_px = *args.max_subframe_step_px;
      o.pipelined = pipelined;
      o.render_processes = args.render_processes;
      // The road geometry is awaited inside, beside the render lanes' set-up and the assets.
      renderer_ = std::make_unique<sim::SceneRenderer>(o, [road] { return road.get(); });
    }
#else
    (void)s;
    (void)road;
    (void)args;
    (void)pipelined;
#endif
  }
  bool renders() const { return renderer_ != nullptr; }
  // Renderer stage times so far (sim/render/gl_renderer.h; zeros for placeholder images).
  StageTimes Stages() const {
    StageTimes st;
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (renderer_) {
      const sim::RenderTimings& t = renderer_->timings();
      st = {t.scene_s, t.blur_s, t.sensor_s, t.subframes, t.triangles};
    }
#endif
    return st;
  }
  // Render worker processes in use, and their CPU seconds so far (0 when rendering in-process).
  int RenderProcesses() const {
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (renderer_) return renderer_->render_processes();
#endif
    return 0;
  }
  double RenderProcessesCpuSeconds() const {
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (renderer_) return renderer_->render_processes_cpu_seconds();
#endif
    return 0.0;
  }

  cv::Mat Exposure(const std::vector<Rigid3d>& poses, int64_t index) {
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (renderer_) return renderer_->RenderExposure(poses, index);
#endif
    cv::Mat img(camera_.height, camera_.width, CV_8UC1, cv::Scalar(128));
    img.at<uint8_t>(0, 0) = uint8_t(index & 0xFF);
    return img;
  }
  // Pipelined exposures: Submit queues frame `index`, Retrieve returns the oldest queued one
  // (at most max_in_flight()); the same images as Exposure, in the same order.
  void Submit(const std::vector<Rigid3d>& poses, int64_t index) {
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (renderer_) {
      renderer_->SubmitExposure(poses, index);
      return;
    }
#endif
    placeholders_.push_back(Exposure(poses, index));
  }
  int max_in_flight() const {
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (renderer_) return sim::SceneRenderer::kMaxInFlight;
#endif
    return 1;
  }
  cv::Mat Retrieve() {
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (renderer_) return renderer_->RetrieveExposure();
#endif
    cv::Mat img = placeholders_.front();
    placeholders_.pop_front();
    return img;
  }
  cv::Mat Depth(const Rigid3d& pose) {
#ifdef ABSLAM_HAVE_SIM_RENDER
    if (renderer_) return renderer_->RenderDepth(pose);
#endif
    (void)pose;
    return cv::Mat(camera_.height, camera_.width, CV_32F, cv::Scalar(0.f));
  }

 private:
  PinholeCamera camera_;
  std::deque<cv::Mat> placeholders_;  // submitted placeholder images
#ifdef ABSLAM_HAVE_SIM_RENDER
  std::unique_ptr<sim::SceneRenderer> renderer_;
#else
  std::unique_ptr<int> renderer_;
#endif
};

struct Costs {
  double physics_s = 0.0, render_s = 0.0, render_cpu_s = 0.0, setup_s = 0.0;
  double wait_s = 0.0;  // pipelined: this thread waiting for a frame from the render lanes
};

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void Progress(bool show, int64_t frame, int64_t total, double s_m) {
  if (!show || (frame % 10 != 0 && frame + 1 != total)) return;
  const int width = 30;
  const int filled = total > 0 ? int(width * std::min<int64_t>(frame + 1, total) / total) : 0;
  std::fprintf(stderr, "\rgenerate [%s%s] frame %lld/%lld  %.0f m",
               std::string(size_t(filled), '=').c_str(),
               std::string(size_t(width - filled), ' ').c_str(), static_cast<long long>(frame) + 1,
               static_cast<long long>(total), s_m);
  std::fflush(stderr);
}

// Bands of rows rendered at their own readout times and stacked (16 bands: one render each).
cv::Mat RollingShutterExposure(ImageSource& source, const sim::StateHistory& history,
                               const PinholeCamera& camera, double t_mid_s, double exposure_s,
                               double readout_s, int64_t index) {
  const int bands = std::min(16, camera.height);
  cv::Mat out;
  for (int b = 0; b < bands; ++b) {
    const int r0 = camera.height * b / bands, r1 = camera.height * (b + 1) / bands;
    const double row = 0.5 * (r0 + r1 - 1);
    const double t_band = t_mid_s + (row / std::max(1, camera.height - 1) - 0.5) * readout_s;
    std::vector<Rigid3d> poses;
    for (double t : sim::ExposureTimes(t_band, exposure_s)) poses.push_back(history.CameraAt(t));
    const cv::Mat img = source.Exposure(poses, index);
    if (out.empty()) out.create(img.size(), img.type());
    img.rowRange(r0, r1).copyTo(out.rowRange(r0, r1));
  }
  return out;
}

// Everything the writer needs besides the frames and IMU samples already collected.
void FillMeta(const sim::Scenario& scenario, const sim::SamplingPlan& plan,
              const PinholeCamera& camera, const Rigid3d& body_from_cam, bool depth,
              sim::SequenceMeta* meta) {
  double path_length = 0.0;
  for (size_t i = 1; i < meta->frames.size(); ++i) {
    path_length += (meta->frames[i].world_from_cam.translation -
                    meta->frames[i - 1].world_from_cam.translation)
                       .norm();
  }
  meta->camera = camera;
  meta->fps = scenario.camera.fps;
  meta->body_from_cam = body_from_cam;
  meta->imu_rate_hz = scenario.imu.rate_hz;
  meta->imu_noise = sim::ImuNoiseFromScenario(scenario);
  meta->scenario_yaml = sim::ScenarioToYaml(scenario);
  meta->scenario_name = scenario.name;
  meta->seed = scenario.seed;
  meta->physics_hz = plan.physics_hz;
  meta->path_length_m = path_length;
  meta->simulated_s = meta->frames.empty() ? 0.0 : double(meta->frames.back().timestamp_ns) * 1e-9;
  meta->has_depth = depth;
}

int RunGenerate(const GenerateArgs& args) {
  const auto wall0 = Clock::now();
  sim::Scenario scenario = sim::LoadScenario(args.scenario);
  sim::ApplyOverrides({args.shake, args.seed, args.duration}, &scenario);
  const sim::SamplingPlan plan = sim::MakeSamplingPlan(scenario.camera.fps, scenario.imu.rate_hz);
  const sim::Road road(scenario.road.route, sim::RoadOptionsFromScenario(scenario));
  const PinholeCamera camera = PinholeCamera::FromHfov(
      scenario.camera.width, scenario.camera.height, scenario.camera.hfov_deg);

  Costs costs;
  sim::WriterOptions wopt;
  wopt.force = args.force;
  sim::SequenceWriter writer(args.out, wopt);
  std::signal(SIGINT, OnGenerateSignal);
  std::signal(SIGTERM, OnGenerateSignal);
  const double h = plan.substep_s();
  const double exposure_s = scenario.camera.exposure_ms * 1e-3;
  // Rolling shutter: rows read out top to bottom over readout_s; the timestamp (and the GT pose)
  // belongs to the middle row. Rendered as horizontal bands, each at its own exposure time.
  const double readout_s = scenario.camera.rolling_shutter_ms * 1e-3;
  const bool pipelined = !args.depth && readout_s <= 0.0;
  // The road's meshes are built once, on a thread of their own: the renderer draws them and the
  // vehicle drives on them (the same vertices). The renderer's scene is built on another thread
  // while this one sets up the vehicle (both take a few hundred ms, independent of each other).
  const std::shared_future<sim::RoadGeometry> road_geometry =
      std::async(std::launch::async, [&road] { return road.BuildGeometry(); }).share();
  std::future<std::unique_ptr<ImageSource>> source_future = std::async(std::launch::async, [&] {
    return std::make_unique<ImageSource>(scenario, camera, road_geometry, args, pipelined);
  });
  const int64_t half_exposure_steps = int64_t(std::ceil(0.5 * (exposure_s + readout_s) / h)) + 1;
  sim::VehicleSim vehicle(road, sim::Road::CollisionSoup(road_geometry.get()),
                          sim::VehicleSimOptionsFromScenario(scenario, h));
  auto t0 = Clock::now();
  vehicle.Start(-half_exposure_steps - 1);
  sim::StateHistory history;
  sim::ImuSynthesizer imu(plan, sim::ImuNoiseFromScenario(scenario));
  sim::SequenceMeta meta;
  history.Push(vehicle.state());
  costs.physics_s += Since(t0);
  const std::unique_ptr<ImageSource> source_ptr = source_future.get();
  ImageSource& source = *source_ptr;
  costs.setup_s = Since(wall0);

  const int64_t max_frames =
      int64_t(std::floor(scenario.duration_s * scenario.camera.fps + 1e-9)) + 1;
  const bool show = !args.quiet && ::isatty(2);
  // Preview: keep a thumbnail of every stride-th frame; the sheet picks evenly among them.
  const int64_t preview_stride = std::max<int64_t>(1, max_frames / 48);
  std::vector<cv::Mat> preview_images;
  std::vector<int64_t> preview_stamps;
  // An image is handed on (writer, preview) once it is back from the renderer.
  auto emit = [&](const cv::Mat& image, int64_t index, int64_t timestamp_ns) {
    if (!args.preview.empty() && index % preview_stride == 0) {
      cv::Mat thumb;
      cv::resize(image, thumb, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      preview_images.push_back(thumb);
      preview_stamps.push_back(timestamp_ns);
    }
    writer.AddImage(timestamp_ns, image);
  };
  std::deque<std::pair<int64_t, int64_t>> in_flight;  // (index, timestamp_ns), oldest first
  auto retrieve_oldest = [&] {
    const auto t_render = Clock::now();
    const double cpu0 = ThreadCpuSeconds();
    const cv::Mat image = source.Retrieve();
    costs.wait_s += Since(t_render);
    costs.render_cpu_s += ThreadCpuSeconds() - cpu0;
    emit(image, in_flight.front().first, in_flight.front().second);
    in_flight.pop_front();
  };
  for (int64_t k = 0; k < max_frames; ++k) {
    if (g_signal.load()) break;
    const int64_t mid_step = k * plan.steps_per_frame;
    t0 = Clock::now();
    while (history.back().step < mid_step + half_exposure_steps) {
      const sim::SubstepState& st = vehicle.Step();
      history.Push(st);
      imu.Feed(st, &meta.imu, &meta.body_gt);
    }
    costs.physics_s += Since(t0);
    const sim::SubstepState* mid = history.AtStep(mid_step);
    Require(mid != nullptr, "generate: internal error, no state at the frame time");
    if (!road.path().closed() && mid->s_m > road.length()) break;  // end of an open route
    sim::CameraSample frame;
    frame.index = k;
    frame.timestamp_ns = plan.TimestampNs(mid_step);
    frame.world_from_cam = mid->world_from_cam;
    frame.s_m = mid->s_m;
    for (double t : sim::ExposureTimes(mid->t_s, exposure_s)) {
      frame.exposure_poses.push_back(t == mid->t_s ? mid->world_from_cam : history.CameraAt(t));
    }
    t0 = Clock::now();
    const double cpu0 = ThreadCpuSeconds();
    if (pipelined) {
      source.Submit(frame.exposure_poses, k);
      in_flight.emplace_back(k, frame.timestamp_ns);
      costs.render_s += Since(t0);
      costs.render_cpu_s += ThreadCpuSeconds() - cpu0;
      if (static_cast<int>(in_flight.size()) >= source.max_in_flight()) retrieve_oldest();
    } else {
      const cv::Mat image =
          readout_s > 0.0
              ? RollingShutterExposure(source, history, camera, mid->t_s, exposure_s, readout_s, k)
              : source.Exposure(frame.exposure_poses, k);
      cv::Mat depth;
      if (args.depth) depth = source.Depth(frame.world_from_cam);
      costs.render_s += Since(t0);
      costs.render_cpu_s += ThreadCpuSeconds() - cpu0;
      emit(image, k, frame.timestamp_ns);
      if (args.depth) writer.AddDepth(frame.timestamp_ns, depth);
    }
    meta.frames.push_back(std::move(frame));
    history.TrimBefore(mid->t_s - 0.5 * exposure_s - 2 * h);
    Progress(show, k, max_frames, meta.frames.back().s_m);
  }
  while (!in_flight.empty() && !g_signal.load()) retrieve_oldest();
  if (show) std::fprintf(stderr, "\n");
  if (const int sig = g_signal.load()) {
    writer.Abort();
    std::fprintf(stderr, "generate: interrupted by signal %d; the partial output was removed\n",
                 sig);
    return 128 + sig;
  }
  Require(meta.frames.size() >= 2,
          "road.route: expected a route long enough for at least 2 frames");
  // IMU and body GT over the frames' time span.
  const int64_t last_ns = meta.frames.back().timestamp_ns;
  while (!meta.imu.empty() && meta.imu.back().timestamp_ns > last_ns) meta.imu.pop_back();
  while (!meta.body_gt.empty() && meta.body_gt.back().timestamp_ns > last_ns)
    meta.body_gt.pop_back();

  FillMeta(scenario, plan, camera, vehicle.body_from_cam_nominal(), args.depth, &meta);
  const double path_length = meta.path_length_m;
  // A vehicle far behind its schedule was stopped: bumps scaled up by --shake can be walls (at
  // shake 6 the default scenario's 8-10 cm bumps are 48-60 cm, and the car stalls at the first).
  // Such a sequence is mostly a standing camera, which monocular SLAM cannot initialise on.
  double route_m = 0.0;
  for (size_t i = 1; i < scenario.road.route.size(); ++i)
    route_m += (scenario.road.route[i] - scenario.road.route[i - 1]).norm();
  const double planned_m = std::min(route_m, scenario.speed_mps * meta.simulated_s);
  if (path_length < 0.8 * planned_m) {
    spdlog::warn(
        "the vehicle covered {:.1f} m of the {:.1f} m planned at {} m/s: it stalled (bumps scaled "
        "by shake.scale {} may be higher than it can climb)",
        path_length, planned_m, scenario.speed_mps, scenario.shake.scale);
  }
  writer.Finish(meta);
  if (!args.preview.empty()) {
#ifdef ABSLAM_HAVE_SIM_RENDER
    sim::ContactSheetOptions sheet;
    sheet.title = scenario.name + " (" + scenario.time_of_day + ", " + scenario.weather + ")";
    sheet.thumb_width = std::min(320, camera.width / 2);
    sim::WriteContactSheet(preview_images, preview_stamps, args.preview, sheet);
    if (!args.quiet) std::printf("generate: preview -> %s\n", args.preview.c_str());
#endif
  }
  const double wall = Since(wall0);
  const double n = double(meta.frames.size());
  timespec cpu{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
  const StageTimes st = source.Stages();
  const double raster_cpu_s = ThreadsCpuSeconds("llvmpipe");
  const double lanes_cpu_s = ThreadsCpuSeconds("render-lane");
  const int workers = source.RenderProcesses();
  const double workers_cpu_s = source.RenderProcessesCpuSeconds();
  const double cpu_s = double(cpu.tv_sec) + 1e-9 * cpu.tv_nsec + workers_cpu_s;
  // Render workers (processes) do what the lanes and the rasteriser threads do in-process.
  char render_cpu[160];
  if (workers > 0) {
    std::snprintf(render_cpu, sizeof render_cpu, "%d render processes %.2f ms (one thread each)",
                  workers, 1e3 * workers_cpu_s / n);
  } else {
    std::snprintf(render_cpu, sizeof render_cpu, "render lanes %.2f ms, rasteriser threads %.2f ms",
                  1e3 * lanes_cpu_s / n, 1e3 * raster_cpu_s / n);
  }
  // Cost split per frame. Wall times of the stages: physics (this thread); render (scene
  // sub-frames: GL calls, llvmpipe's vertex processing and binning, waiting for its rasteriser
  // threads, except with one sub-frame: then that wait is in the read-back) and blur (gather or
  // accumulation, read-back included), on the render lanes when
  // frames are pipelined; sensor (noise, 8-bit encoding). Then CPU per thread group: this thread
  // (physics, sensor, and the time it waited for frames), the render lanes (GL calls, vertex
  // work, binning), llvmpipe's rasteriser threads (pixels), or the render worker processes
  // (all of that), the writer's PNG encoder; the total includes the worker processes.
  std::printf(
      "generate: %zu frames, %.1f m, %.2f s simulated, %.2f s wall, %.1f fps (%.1f after set-up) "
      "(per frame: physics %.2f ms, render %.2f ms (%.2f sub-frames, %.0f triangles drawn), "
      "blur %.2f ms, sensor %.2f ms; cpu: %.2f ms in this thread (waited %.2f ms for frames), "
      "%s, encode %.2f ms on the writer thread; "
      "process cpu %.2f s = %.2f ms per frame, set-up %.2f s%s) -> %s\n",
      meta.frames.size(), path_length, meta.simulated_s, wall, n / wall,
      n / std::max(1e-9, wall - costs.setup_s), 1e3 * costs.physics_s / n, 1e3 * st.scene_s / n,
      double(st.subframes) / n, double(st.triangles) / n, 1e3 * st.blur_s / n,
      1e3 * st.sensor_s / n, 1e3 * ThreadCpuSeconds() / n, 1e3 * costs.wait_s / n, render_cpu,
      1e3 * writer.encode_seconds() / n, cpu_s, 1e3 * cpu_s / n, costs.setup_s,
      source.renders() ? "" : "; placeholder images", writer.out_dir().c_str());
  return 0;
}

}  // namespace

Command AddGenerate(CLI::App& parent) {
  Command cmd;
  auto args = std::make_shared<GenerateArgs>();
#ifdef ABSLAM_DEFAULT_SCENES_ROOT
  args->scenes_root = ABSLAM_DEFAULT_SCENES_ROOT;
#endif
  cmd.app = parent.add_subcommand(
      "generate", "simulate a scenario and write a sequence folder (SPEC.md section 3)");
  cmd.app->add_option("scenario", args->scenario, "scenario YAML (SPEC.md section 2)")->required();
  cmd.app->add_option("-o,--output", args->out, "sequence folder to write")->required();
  cmd.app->add_option("--shake", args->shake, "override shake.scale");
  cmd.app->add_option("--seed", args->seed, "override seed");
  cmd.app->add_option("--duration", args->duration, "override duration_s (seconds)");
  cmd.app->add_flag("--quiet", args->quiet, "no progress bar");
  cmd.app->add_flag("--force", args->force, "replace an existing output folder");
  cmd.app->add_flag("--depth", args->depth,
                    "also write metric depth (16-bit PNG, mm) under mav0/depth0");
  CLI::Option* preview =
      cmd.app
          ->add_option("--preview", args->preview,
                       "also write a contact sheet PNG of evenly spaced frames (default file: "
                       "SEQ_DIR-preview.png, beside the folder)")
          ->expected(0, 1);
  cmd.app
      ->add_option("--blur", args->blur,
                   "exposure blur: reproject (draw the mid-exposure pose, trace the other "
                   "sub-frames through its depth; default) or render (draw every sub-frame)")
      ->check(CLI::IsMember({"reproject", "render"}));
  cmd.app
      ->add_option("--max-subframe-step", args->max_subframe_step_px,
                   "blur sub-frames are thinned until consecutive ones move the image by at "
                   "most this many pixels (default 1.5; 0 = every one of the 9 poses)")
      ->check(CLI::NonNegativeNumber);
  cmd.app
      ->add_option(
          "--render-processes", args->render_processes,
          "render frames in this many worker processes, each on one thread (default 2, 0 in "
          "sanitizer builds; "
          "0 = two render threads in this process sharing llvmpipe's rasteriser; the "
          "images are the same)")
      ->check(CLI::Range(0, 16));
  cmd.app->add_option("--scenes", args->scenes_root,
                      "folder holding scenes/<name> (default: the source tree's)");
  cmd.app->add_flag(
      "--placeholder-images", args->placeholder,
      "write flat placeholder images instead of rendering (tests of the non-visual outputs)");
  cmd.run = [args, preview] {
    if (preview->count() > 0 && args->preview.empty()) {
      std::string dir = args->out;
      while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
      args->preview = dir + "-preview.png";
    }
    return RunGenerate(*args);
  };
  return cmd;
}

}  // namespace abslam::cli
