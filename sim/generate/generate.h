// The simulator's main loop as a library call: scenario -> road -> physics -> sensors ->
// renderer -> post-render image stages -> sink. GenerateSequence steps the vehicle, samples the
// camera at mid-exposure (poses over the open shutter, rolling-shutter bands), renders each
// frame, runs the image stages, hands the image to the sink, synthesises the IMU, and finishes
// the sink with the sequence's metadata. The frame loop and where a stage plugs in:
// docs/simulator.md.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "sim/render/scene_renderer.h"
#include "sim/scenario/scenario.h"
#include "sim/writer/frame_sink.h"

namespace abslam::sim {

struct GenerateOptions {
  std::filesystem::path scenes_root;  // folder holding scenes/<name>/
  bool depth = false;                 // also render metric depth per frame (FrameSink::AddDepth)
  bool placeholder_images = false;    // flat images instead of rendering (non-visual tests)
  std::string blur = RendererOptions{}.blur;  // exposure blur: "reproject" or "render"
  double max_subframe_step_px = RendererOptions{}.max_subframe_step_px;
  // Pipelined grey frames are rendered by this many worker processes (0 = render threads in
  // this process; the images are the same): RendererOptions::render_processes.
  int render_processes = 0;
  // Polled once per frame; a non-zero value stops the loop, aborts the sink and is returned as
  // GenerateReport::interrupted_by (a signal number). Null: never interrupted.
  const std::atomic<int>* interrupt = nullptr;
  // Called after each frame with (frame index, frames planned, distance along the road in m).
  std::function<void(int64_t, int64_t, double)> progress;
  void Check() const;
};

// Where the time went, summed over the sequence (wall seconds unless named cpu).
struct GenerateCosts {
  double setup_s = 0.0;             // from the call to the first frame (scene, contexts, vehicle)
  double wall_s = 0.0;              // the whole call
  double physics_s = 0.0;           // vehicle stepping and IMU synthesis
  double submit_s = 0.0;            // rendering calls on this thread (submitting, when pipelined)
  double wait_s = 0.0;              // pipelined: waiting for a frame from the renderer
  double thread_cpu_s = 0.0;        // the calling thread, from its start
  double render_lanes_cpu_s = 0.0;  // threads "render-lane*"
  double rasteriser_cpu_s = 0.0;    // llvmpipe's rasteriser threads
  double render_processes_cpu_s = 0.0;  // render worker processes (0 without)
  double process_cpu_s = 0.0;           // this process plus the render worker processes
  int render_processes = 0;             // worker processes in use
  // Renderer stages (gl_renderer.h's RenderTimings): scene draws, blur, sensor model.
  double scene_s = 0.0, blur_s = 0.0, sensor_s = 0.0;
  int64_t subframes = 0, triangles = 0;
};

struct GenerateReport {
  int interrupted_by = 0;      // the interrupt's value when stopped early (sink aborted), else 0
  int64_t frames = 0;          // frames handed to the sink
  double path_length_m = 0.0;  // camera path over the frames
  double planned_m = 0.0;      // what the schedule asked for over that time
  double simulated_s = 0.0;    // timestamp of the last frame
  bool stalled = false;        // covered less than 80% of planned_m (bumps it cannot climb)
  bool rendered = false;       // false: placeholder images
  GenerateCosts costs;
};

// Frames the scenario asks for (the route may end before).
int64_t MaxFrames(const Scenario& scenario);

// Generates the scenario's sequence into sink, ending with sink.Finish (or sink.Abort when
// interrupted). Throws InputError for a scenario the simulator cannot run (a route too short
// for 2 frames, a missing scene), after aborting the sink.
GenerateReport GenerateSequence(const Scenario& scenario, const GenerateOptions& options,
                                FrameSink& sink);

// One line of figures per frame: stages, CPU per thread group, set-up (for `abslam generate`).
std::string CostSummary(const GenerateReport& report, double encode_cpu_s);

}  // namespace abslam::sim
