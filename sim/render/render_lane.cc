#include "sim/render/render_lane.h"

#include <pthread.h>

#include <stdexcept>
#include <utility>

namespace abslam::sim {

RenderLane::RenderLane(std::function<std::unique_ptr<GlRenderer>()> make) {
  Post([this, make = std::move(make)] {
    try {
      gl_ = make();
    } catch (...) {
      make_error_ = std::current_exception();
    }
  });
  thread_ = std::thread(&RenderLane::Loop, this);
}

RenderLane::~RenderLane() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

GlRenderer& RenderLane::Renderer() {
  if (make_error_) std::rethrow_exception(make_error_);
  if (!gl_) throw std::logic_error("RenderLane: no renderer");
  return *gl_;
}

void RenderLane::Post(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
}

RenderTimings RenderLane::timings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return timings_;
}

void RenderLane::Loop() {
  pthread_setname_np(pthread_self(), "render-lane");  // for per-thread CPU figures
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) break;  // stopped and drained
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job();
    if (gl_) {
      std::lock_guard<std::mutex> lock(mutex_);
      timings_ = gl_->timings();
    }
  }
  gl_.reset();  // the GL context is destroyed on the thread that used it
}

}  // namespace abslam::sim
