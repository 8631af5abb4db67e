// Render workers as processes of their own. llvmpipe has one rasteriser per process (one OSMesa
// screen), shared by every context: with two render lanes on threads, both lanes' frames are
// split over the same rasteriser threads, each frame's tiles go to both cores, and the lanes,
// rasteriser threads, simulation and encoder (six threads) contend for two cores. A forked
// worker has its own OSMesa and renders each frame on one thread (LP_NUM_THREADS=0) from vertex
// work to read-back, so a frame's data stays in one core's caches. On two cores that gives more
// frames per second than the lanes (figures: docs/simulator.md).
//
// Frames go round the workers in submission order and come back from each in order; the
// images are the same bytes as the lanes' (tests/sim/render/render_process_test.cc). Linear
// grey images come back through shared memory, requests and replies through a socket pair.
// A worker that fails or dies makes the next Retrieve throw, naming the worker and the cause.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/render/appearance.h"
#include "sim/render/gl_renderer.h"
#include "sim/render/render_types.h"
#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam::sim {

struct PreparedScene;

class RenderProcesses {
 public:
  struct Setup {
    PinholeCamera camera;
    std::shared_ptr<const PreparedScene> scene;  // GlRenderer::Prepare, grey
    Appearance appearance;
    std::vector<PointLight> lamps;  // used when appearance.street_lamps
  };
  // True while this process has never made an OSMesa context: a fork made after that would
  // inherit a screen whose rasteriser threads do not exist in the child.
  static bool CanFork();
  // Forks `workers` processes (each sets itself up on its own) that take up to
  // `jobs_per_worker` frames each before one is retrieved. Throws std::runtime_error when the
  // process cannot fork (or CanFork() is false).
  RenderProcesses(const Setup& setup, int workers, int jobs_per_worker);
  // Closes the sockets: each worker finishes its frame in hand and exits; they are reaped.
  ~RenderProcesses();
  RenderProcesses(const RenderProcesses&) = delete;
  RenderProcesses& operator=(const RenderProcesses&) = delete;

  int workers() const { return static_cast<int>(workers_.size()); }
  pid_t pid(int worker) const { return workers_.at(static_cast<size_t>(worker)).pid; }
  // Queues one exposure (GlRenderer::RenderRowsLinear) on `worker`.
  void Submit(int worker, const std::vector<std::vector<Rigid3d>>& bands, double time_s,
              bool reproject);
  // The oldest frame submitted to `worker`: linear luminance, CV_32F, in the shared memory
  // itself (no copy): valid until the next Submit to that worker.
  cv::Mat Retrieve(int worker);
  // Mean linear luminance of one sub-frame (auto-exposure metering), on worker 0; nothing may be
  // in flight there.
  float Meter(const Rigid3d& world_from_cam, double time_s);
  // Summed over the workers, as of their last replies.
  RenderTimings timings() const;
  double cpu_seconds() const;

 private:
  struct Worker {
    pid_t pid = -1;
    int fd = -1;             // parent's end of the socket pair
    float* slots = nullptr;  // jobs_per_worker images, shared with the worker
    int64_t submitted = 0, retrieved = 0;
    RenderTimings timings;
    double cpu_s = 0.0;
  };
  struct Reply;
  // The next reply of `worker` (for its job `job`); throws when it fails, dies or hangs.
  Reply Await(int worker, int64_t job);
  // What became of a worker whose socket failed (it is reaped), as an error message.
  std::string Fate(int worker, int64_t job);
  void Stop();

  int w_ = 0, h_ = 0, jobs_per_worker_ = 0;
  size_t slot_floats_ = 0;
  std::vector<Worker> workers_;
};

}  // namespace abslam::sim
