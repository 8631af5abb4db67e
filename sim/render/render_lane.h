// A GlRenderer on a thread of its own. An OSMesa context belongs to one thread, and llvmpipe
// waits for every frame queued on the process's rasteriser threads when one is read back, so
// the generator pipelines with two lanes (two contexts, two threads): one lane's vertex work
// and binning overlap the other's rasterisation. Tasks run in the order they were queued.
// The generator's pipelined frames go to forked worker processes instead when it can
// (render_process.h: one rasteriser each, faster on 2 cores); lanes serve the rest.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>

#include "sim/render/gl_renderer.h"

namespace abslam::sim {

class RenderLane {
 public:
  // Starts the thread and queues make() on it as the first task; if make throws, every later
  // task's future rethrows that exception.
  explicit RenderLane(std::function<std::unique_ptr<GlRenderer>()> make);
  // Finishes the queued tasks, then destroys the renderer on the lane's thread.
  ~RenderLane();
  RenderLane(const RenderLane&) = delete;
  RenderLane& operator=(const RenderLane&) = delete;

  // Queues fn(renderer) on the lane's thread; the future holds its result or exception.
  template <typename T>
  std::future<T> Run(std::function<T(GlRenderer&)> fn) {
    auto task = std::make_shared<std::packaged_task<T()>>([this, fn] { return fn(Renderer()); });
    std::future<T> result = task->get_future();
    Post([task] { (*task)(); });
    return result;
  }

  // The renderer's timings after the last finished task.
  RenderTimings timings() const;

 private:
  GlRenderer& Renderer();  // on the lane's thread: the renderer, or make()'s exception
  void Post(std::function<void()> job);
  void Loop();

  std::unique_ptr<GlRenderer> gl_;  // used on the lane's thread only
  std::exception_ptr make_error_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  bool stop_ = false;
  RenderTimings timings_;  // guarded by mutex_
  std::thread thread_;
};

}  // namespace abslam::sim
