// GenerateSequence's frame loop. Per frame k:
//   1. Physics: the vehicle is stepped until the history covers the frame's open shutter (and
//      its rolling-shutter readout); each substep feeds the IMU synthesiser.
//   2. Sample: the camera pose at mid-exposure and the sub-frame poses over the shutter.
//   3. Render: pipelined (Submit now, Retrieve the oldest once kMaxInFlight are queued, so that
//      physics, rendering and encoding overlap) or one frame at a time (depth, rolling shutter).
//   4. Emit, in frame order, once an image is back: the post-render image stages
//      (image_stage.h), then the sink.
// Set-up overlaps too: the road's meshes are built on one thread, the renderer's scene on
// another, while this one sets up the vehicle.
#include "sim/generate/generate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <future>
#include <memory>
#include <utility>
#include <vector>

#include "sim/generate/cpu_time.h"
#include "sim/generate/image_source.h"
#include "sim/generate/image_stage.h"
#include "sim/physics/vehicle_sim.h"
#include "sim/road/road.h"
#include "sim/sensors/sensors.h"
#include "slam/util/error.h"

namespace abslam::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Rolling shutter: rows are read out top to bottom over readout_s, and the frame's timestamp
// (and its ground-truth pose) is the middle row's. Bands of rows are rendered at their own
// readout times and stacked (16 bands: one render each).
cv::Mat RollingShutterExposure(ImageSource& source, const StateHistory& history,
                               const PinholeCamera& camera, double t_mid_s, double exposure_s,
                               double readout_s, int64_t index) {
  const int bands = std::min(16, camera.height);
  cv::Mat out;
  for (int b = 0; b < bands; ++b) {
    const int r0 = camera.height * b / bands, r1 = camera.height * (b + 1) / bands;
    const double row = 0.5 * (r0 + r1 - 1);
    const double t_band = t_mid_s + (row / std::max(1, camera.height - 1) - 0.5) * readout_s;
    std::vector<Rigid3d> poses;
    for (double t : ExposureTimes(t_band, exposure_s)) poses.push_back(history.CameraAt(t));
    const cv::Mat img = source.Exposure(poses, index);
    if (out.empty()) out.create(img.size(), img.type());
    img.rowRange(r0, r1).copyTo(out.rowRange(r0, r1));
  }
  return out;
}

double RouteLength(const Scenario& scenario) {
  double route_m = 0.0;
  for (size_t i = 1; i < scenario.road.route.size(); ++i)
    route_m += (scenario.road.route[i] - scenario.road.route[i - 1]).norm();
  return route_m;
}

// Everything the sink needs besides the frames and IMU samples already collected.
void FillMeta(const Scenario& scenario, const SamplingPlan& plan, const PinholeCamera& camera,
              const Rigid3d& body_from_cam, bool depth, SequenceMeta* meta) {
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
  meta->imu_noise = ImuNoiseFromScenario(scenario);
  meta->scenario_yaml = ScenarioToYaml(scenario);
  meta->scenario_name = scenario.name;
  meta->seed = scenario.seed;
  meta->physics_hz = plan.physics_hz;
  meta->path_length_m = path_length;
  meta->simulated_s = meta->frames.empty() ? 0.0 : double(meta->frames.back().timestamp_ns) * 1e-9;
  meta->has_depth = depth;
}

// The state of one GenerateSequence call; Run() is the frame loop.
class FrameLoop {
 public:
  FrameLoop(const Scenario& scenario, const GenerateOptions& options, FrameSink& sink)
      : scenario_(scenario),
        options_(options),
        sink_(sink),
        plan_(MakeSamplingPlan(scenario.camera.fps, scenario.imu.rate_hz)),
        road_(scenario.road.route, RoadOptionsFromScenario(scenario)),
        camera_(PinholeCamera::FromHfov(scenario.camera.width, scenario.camera.height,
                                        scenario.camera.hfov_deg)),
        h_(plan_.substep_s()),
        exposure_s_(scenario.camera.exposure_ms * 1e-3),
        readout_s_(scenario.camera.rolling_shutter_ms * 1e-3),
        pipelined_(!options.depth && readout_s_ <= 0.0),
        half_exposure_steps_(int64_t(std::ceil(0.5 * (exposure_s_ + readout_s_) / h_)) + 1),
        imu_(plan_, ImuNoiseFromScenario(scenario)),
        stages_(ImageStagesFromScenario(scenario)) {}

  GenerateReport Run();

 private:
  bool Interrupted() const { return options_.interrupt && options_.interrupt->load() != 0; }
  void SetUp();
  // Steps the vehicle until the history reaches `step` (feeding the IMU).
  void StepPhysicsTo(int64_t step);
  // The frame at mid-exposure substep mid, with its sub-frame poses over the open shutter.
  CameraSample Sample(int64_t k, const SubstepState& mid) const;
  void Render(const CameraSample& frame, const SubstepState& mid);
  void RetrieveOldest();
  // Every rendered image passes here once, in frame order: the post-render stages, then the sink.
  void Emit(const cv::Mat& rendered, int64_t index, int64_t timestamp_ns);
  GenerateReport Finish();

  const Scenario& scenario_;
  const GenerateOptions& options_;
  FrameSink& sink_;
  const SamplingPlan plan_;
  const Road road_;
  const PinholeCamera camera_;
  // The view the renderer draws: the output camera as the image stages need it (wider for a
  // lens remap).
  PinholeCamera RenderCamera() const {
    PinholeCamera c = camera_;
    for (const auto& stage : stages_) c = stage->RenderCamera(c);
    return c;
  }
  const double h_, exposure_s_, readout_s_;
  const bool pipelined_;
  const int64_t half_exposure_steps_;
  const Clock::time_point wall0_ = Clock::now();
  GenerateCosts costs_;
  std::unique_ptr<VehicleSim> vehicle_;
  std::unique_ptr<ImageSource> source_;
  StateHistory history_;
  ImuSynthesizer imu_;
  ImageStages stages_;
  SequenceMeta meta_;
  std::deque<std::pair<int64_t, int64_t>> in_flight_;  // (index, timestamp_ns), oldest first
};

void FrameLoop::SetUp() {
  // The road's meshes are built once, on a thread of their own: the renderer draws them and the
  // vehicle drives on them (the same vertices). The renderer's scene is built on another thread
  // while this one sets up the vehicle (independent of each other).
  const std::shared_future<RoadGeometry> road_geometry =
      std::async(std::launch::async, [this] { return road_.BuildGeometry(); }).share();
  ImageSourceOptions so;
  so.placeholder = options_.placeholder_images;
  so.scenes_root = options_.scenes_root;
  so.blur = options_.blur;
  so.max_subframe_step_px = options_.max_subframe_step_px;
  so.render_processes = options_.render_processes;
  so.pipelined = pipelined_;
  std::future<std::unique_ptr<ImageSource>> source_future =
      std::async(std::launch::async, [this, road_geometry, so] {
        return std::make_unique<ImageSource>(scenario_, RenderCamera(), road_geometry, so);
      });
  vehicle_ = std::make_unique<VehicleSim>(road_, Road::CollisionSoup(road_geometry.get()),
                                          VehicleSimOptionsFromScenario(scenario_, h_));
  const auto t0 = Clock::now();
  vehicle_->Start(-half_exposure_steps_ - 1);
  history_.Push(vehicle_->state());
  costs_.physics_s += Since(t0);
  source_ = source_future.get();
  costs_.setup_s = Since(wall0_);
}

void FrameLoop::StepPhysicsTo(int64_t step) {
  const auto t0 = Clock::now();
  while (history_.back().step < step) {
    const SubstepState& st = vehicle_->Step();
    history_.Push(st);
    imu_.Feed(st, &meta_.imu, &meta_.body_gt);
  }
  costs_.physics_s += Since(t0);
}

CameraSample FrameLoop::Sample(int64_t k, const SubstepState& mid) const {
  CameraSample frame;
  frame.index = k;
  frame.timestamp_ns = plan_.TimestampNs(mid.step);
  frame.world_from_cam = mid.world_from_cam;
  frame.s_m = mid.s_m;
  for (double t : ExposureTimes(mid.t_s, exposure_s_)) {
    frame.exposure_poses.push_back(t == mid.t_s ? mid.world_from_cam : history_.CameraAt(t));
  }
  return frame;
}

void FrameLoop::Render(const CameraSample& frame, const SubstepState& mid) {
  const auto t0 = Clock::now();
  if (pipelined_) {
    source_->Submit(frame.exposure_poses, frame.index);
    in_flight_.emplace_back(frame.index, frame.timestamp_ns);
    costs_.submit_s += Since(t0);
    if (static_cast<int>(in_flight_.size()) >= source_->max_in_flight()) RetrieveOldest();
    return;
  }
  const cv::Mat image = readout_s_ > 0.0
                            ? RollingShutterExposure(*source_, history_, RenderCamera(), mid.t_s,
                                                     exposure_s_, readout_s_, frame.index)
                            : source_->Exposure(frame.exposure_poses, frame.index);
  cv::Mat depth;
  if (options_.depth) depth = source_->Depth(frame.world_from_cam);
  for (const auto& stage : stages_) depth = options_.depth ? stage->ApplyDepth(depth) : depth;
  costs_.submit_s += Since(t0);
  Emit(image, frame.index, frame.timestamp_ns);
  if (options_.depth) sink_.AddDepth(frame.timestamp_ns, depth);
}

void FrameLoop::RetrieveOldest() {
  const auto t0 = Clock::now();
  const cv::Mat image = source_->Retrieve();
  costs_.wait_s += Since(t0);
  Emit(image, in_flight_.front().first, in_flight_.front().second);
  in_flight_.pop_front();
}

void FrameLoop::Emit(const cv::Mat& rendered, int64_t index, int64_t timestamp_ns) {
  if (stages_.empty()) {
    sink_.AddImage(timestamp_ns, rendered);
    return;
  }
  const FrameInfo info{index, timestamp_ns, exposure_s_};
  sink_.AddImage(timestamp_ns, ApplyImageStages(stages_, rendered, info));
}

GenerateReport FrameLoop::Run() {
  SetUp();
  const int64_t max_frames = MaxFrames(scenario_);
  for (int64_t k = 0; k < max_frames; ++k) {
    if (Interrupted()) break;
    const int64_t mid_step = k * plan_.steps_per_frame;
    StepPhysicsTo(mid_step + half_exposure_steps_);
    const SubstepState* mid = history_.AtStep(mid_step);
    Require(mid != nullptr, "generate: internal error, no state at the frame time");
    if (!road_.path().closed() && mid->s_m > road_.length()) break;  // end of an open route
    CameraSample frame = Sample(k, *mid);
    Render(frame, *mid);
    meta_.frames.push_back(std::move(frame));
    history_.TrimBefore(mid->t_s - 0.5 * exposure_s_ - 2 * h_);
    if (options_.progress) options_.progress(k, max_frames, meta_.frames.back().s_m);
  }
  while (!in_flight_.empty() && !Interrupted()) RetrieveOldest();
  if (Interrupted()) {
    sink_.Abort();
    GenerateReport report;
    report.interrupted_by = options_.interrupt->load();
    report.frames = int64_t(meta_.frames.size());
    return report;
  }
  return Finish();
}

GenerateReport FrameLoop::Finish() {
  Require(meta_.frames.size() >= 2,
          "road.route: expected a route long enough for at least 2 frames");
  // IMU and body ground truth over the frames' time span.
  const int64_t last_ns = meta_.frames.back().timestamp_ns;
  while (!meta_.imu.empty() && meta_.imu.back().timestamp_ns > last_ns) meta_.imu.pop_back();
  while (!meta_.body_gt.empty() && meta_.body_gt.back().timestamp_ns > last_ns)
    meta_.body_gt.pop_back();
  FillMeta(scenario_, plan_, camera_, vehicle_->body_from_cam_nominal(), options_.depth, &meta_);
  for (const auto& stage : stages_) stage->FillMeta(&meta_);

  GenerateReport report;
  report.frames = int64_t(meta_.frames.size());
  report.path_length_m = meta_.path_length_m;
  report.simulated_s = meta_.simulated_s;
  report.rendered = source_->renders();
  // A vehicle far behind its schedule was stopped: bumps scaled up by shake.scale can be walls
  // it cannot climb. Such a sequence is mostly a standing camera, which monocular SLAM cannot
  // initialise on.
  report.planned_m = std::min(RouteLength(scenario_), scenario_.speed_mps * meta_.simulated_s);
  report.stalled = report.path_length_m < 0.8 * report.planned_m;
  if (report.stalled) {
    spdlog::warn(
        "the vehicle covered {:.1f} m of the {:.1f} m planned at {} m/s: it stalled (bumps scaled "
        "by shake.scale {} may be higher than it can climb)",
        report.path_length_m, report.planned_m, scenario_.speed_mps, scenario_.shake.scale);
  }
  sink_.Finish(meta_);

  GenerateCosts& c = costs_;
  c.wall_s = Since(wall0_);
  const StageTimes st = source_->Stages();
  c.scene_s = st.scene_s;
  c.blur_s = st.blur_s;
  c.sensor_s = st.sensor_s;
  c.subframes = st.subframes;
  c.triangles = st.triangles;
  c.rasteriser_cpu_s = ThreadsCpuSeconds("llvmpipe");
  c.render_lanes_cpu_s = ThreadsCpuSeconds("render-lane");
  c.render_processes = source_->RenderProcesses();
  c.render_processes_cpu_s = source_->RenderProcessesCpuSeconds();
  c.process_cpu_s = ProcessCpuSeconds() + c.render_processes_cpu_s;
  c.thread_cpu_s = ThreadCpuSeconds();
  for (const auto& stage : stages_) c.image_stages_s += stage->seconds();
  report.costs = c;
  return report;
}

}  // namespace

void GenerateOptions::Check() const {
  Require(blur == "reproject" || blur == "render",
          "generate: blur: expected reproject or render, got " + blur);
  Require(max_subframe_step_px >= 0.0, "generate: max_subframe_step_px: expected >= 0");
  Require(render_processes >= 0 && render_processes <= 16,
          "generate: render_processes: expected 0..16");
}

int64_t MaxFrames(const Scenario& scenario) {
  return int64_t(std::floor(scenario.duration_s * scenario.camera.fps + 1e-9)) + 1;
}

GenerateReport GenerateSequence(const Scenario& scenario, const GenerateOptions& options,
                                FrameSink& sink) {
  options.Check();
  try {
    FrameLoop loop(scenario, options, sink);
    return loop.Run();
  } catch (...) {
    sink.Abort();
    throw;
  }
}

std::string CostSummary(const GenerateReport& r, double encode_cpu_s) {
  const GenerateCosts& c = r.costs;
  const double n = double(r.frames);
  // Render workers (processes) do what the lanes and the rasteriser threads do in-process.
  char render_cpu[160];
  if (c.render_processes > 0) {
    std::snprintf(render_cpu, sizeof render_cpu, "%d render processes %.2f ms (one thread each)",
                  c.render_processes, 1e3 * c.render_processes_cpu_s / n);
  } else {
    std::snprintf(render_cpu, sizeof render_cpu, "render lanes %.2f ms, rasteriser threads %.2f ms",
                  1e3 * c.render_lanes_cpu_s / n, 1e3 * c.rasteriser_cpu_s / n);
  }
  // Wall times of the stages: physics (this thread); render (scene sub-frames: GL calls,
  // llvmpipe's vertex processing and binning, waiting for its rasteriser threads, except with
  // one sub-frame: then that wait is in the read-back) and blur (gather or accumulation,
  // read-back included), on the render lanes when frames are pipelined; sensor (noise, 8-bit
  // encoding). Then CPU per thread group: this thread (physics, sensor, and the time it waited
  // for frames), the render lanes (GL calls, vertex work, binning), llvmpipe's rasteriser
  // threads (pixels), or the render worker processes (all of that), the PNG encoder; the total
  // includes the worker processes.
  char line[1024];
  std::snprintf(
      line, sizeof line,
      "%lld frames, %.1f m, %.2f s simulated, %.2f s wall, %.1f fps (%.1f after set-up) "
      "(per frame: physics %.2f ms, render %.2f ms (%.2f sub-frames, %.0f triangles drawn), "
      "blur %.2f ms, sensor %.2f ms; cpu: %.2f ms in this thread (waited %.2f ms for frames), "
      "%s, encode %.2f ms on the writer thread; "
      "process cpu %.2f s = %.2f ms per frame, set-up %.2f s%s)",
      static_cast<long long>(r.frames), r.path_length_m, r.simulated_s, c.wall_s, n / c.wall_s,
      n / std::max(1e-9, c.wall_s - c.setup_s), 1e3 * c.physics_s / n, 1e3 * c.scene_s / n,
      double(c.subframes) / n, double(c.triangles) / n, 1e3 * c.blur_s / n, 1e3 * c.sensor_s / n,
      1e3 * c.thread_cpu_s / n, 1e3 * c.wait_s / n, render_cpu, 1e3 * encode_cpu_s / n,
      c.process_cpu_s, 1e3 * c.process_cpu_s / n, c.setup_s,
      r.rendered ? "" : "; placeholder images");
  std::string summary = line;
  // The camera model (image stages) on this thread: lens remap, photometric chain, metering.
  if (c.image_stages_s > 0.0) {
    std::snprintf(line, sizeof line, " (image stages %.2f ms per frame on this thread)",
                  1e3 * c.image_stages_s / n);
    summary += line;
  }
  return summary;
}

}  // namespace abslam::sim
