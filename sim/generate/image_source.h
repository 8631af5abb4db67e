// Where the frame loop's images come from: the scene renderer (sim/render/scene_renderer.h), or
// flat placeholder images (tests of the non-visual outputs, without the cost of rendering). Both
// answer the same calls; pipelined frames come back in the order they were submitted.
#pragma once

#include <cstdint>
#include <deque>
#include <future>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/render/scene_renderer.h"
#include "sim/scenario/scenario.h"
#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam::sim {

struct ImageSourceOptions {
  bool placeholder = false;           // flat grey images (frame index in pixel (0,0))
  std::filesystem::path scenes_root;  // RendererOptions::scenes_root
  std::string blur = RendererOptions{}.blur;
  double max_subframe_step_px = RendererOptions{}.max_subframe_step_px;
  int render_processes = 0;  // RendererOptions::render_processes
  bool pipelined = false;    // frames will come through Submit/Retrieve
};

// Renderer stage times summed over the frames so far (zeros for placeholder images).
struct StageTimes {
  double scene_s = 0.0, blur_s = 0.0, sensor_s = 0.0;
  int64_t subframes = 0, triangles = 0;
};

class ImageSource {
 public:
  // road: the road's meshes (Road::BuildGeometry), possibly still being built on another thread;
  // the renderer awaits them beside its own set-up.
  ImageSource(const Scenario& scenario, const PinholeCamera& camera,
              const std::shared_future<RoadGeometry>& road, const ImageSourceOptions& options);

  bool renders() const { return renderer_ != nullptr; }
  StageTimes Stages() const;
  // Render worker processes in use, and their CPU seconds so far (0 when rendering in-process).
  int RenderProcesses() const;
  double RenderProcessesCpuSeconds() const;

  // One exposure over the given sub-frame poses; index seeds the per-frame noise.
  cv::Mat Exposure(const std::vector<Rigid3d>& world_from_cam_subframes, int64_t index);
  // Pipelined exposures: Submit queues frame `index`, Retrieve returns the oldest queued one (at
  // most max_in_flight() queued); the same images as Exposure, in the same order.
  void Submit(const std::vector<Rigid3d>& world_from_cam_subframes, int64_t index);
  cv::Mat Retrieve();
  int max_in_flight() const;
  // Metric depth along the optical axis (CV_32F metres; zeros for placeholders).
  cv::Mat Depth(const Rigid3d& world_from_cam);

 private:
  PinholeCamera camera_;
  std::deque<cv::Mat> placeholders_;  // submitted placeholder images
  std::unique_ptr<SceneRenderer> renderer_;
};

}  // namespace abslam::sim
