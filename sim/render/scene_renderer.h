// The one entry point the generator uses to turn poses into images. It owns the off-screen
// OpenGL context (OSMesa), the scene (road geometry from sim/road plus objects placed along
// the route), lighting and weather, exposure blur and sensor noise. Frames: world z up;
// camera optical frame x right, y down, z forward; pixels as in slam/geometry/camera.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/geometry/road_geometry.h"
#include "sim/render/gl_renderer.h"
#include "sim/render/render_types.h"
#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam::sim {

struct RendererOptions {
  PinholeCamera camera;               // exactly the pinhole written to calib.yaml
  std::filesystem::path scenes_root;  // folder holding scenes/<name>/
  std::string scene = "town";         // scenes_root/<scene>/scene.yaml; "none" = road only
  std::string time_of_day = "day";    // day | night
  std::string weather = "clear";      // clear | rain | snow
  double noise_sigma = 1.0;           // additive Gaussian, grey levels
  uint64_t seed = 0;
  bool grey = true;              // write 8-bit grey (else 8-bit BGR)
  double fps = 30.0;             // frame_index / fps = time of falling rain and snow
  bool shot_noise = true;        // signal-dependent noise (grows with night-time gain)
  bool vignetting = true;        // darker image corners
  bool shadows = false;          // the sun casts shadows (day; Appearance::sun_shadows)
  SceneGeometry extra_geometry;  // added to the scene as is (test markers, props)
  // Exposure blur adapts the number of rendered sub-frames to the image-space motion: the
  // given poses are thinned (evenly) until consecutive ones move the image by at most this
  // many pixels (measured at 2 m depth over the image). 0 = always render every pose.
  double max_subframe_step_px = 1.5;
  // Exposure blur method: "render" draws every sub-frame (exact, occlusions included);
  // "reproject" draws the middle sub-frame once and traces the others back into it through
  // its depth (exact camera motion, approximate only at depth edges; several times faster, and
  // close to "render" on average: tests/sim/render/appearance_test.cc, docs/simulator.md).
  std::string blur = "reproject";
  // Frames will come through SubmitExposure: the second render lane is set up at once, beside
  // the first and while the scene is built, instead of on the first submitted frame.
  bool pipelined = false;
  // Pipelined grey frames are rendered by this many forked worker processes
  // (render_process.h) instead of the render lanes: more frames per second on two cores, same
  // bytes. 0 = lanes. Falls back to the lanes when this process has made an OSMesa
  // context before (a fork would not have its rasteriser) or cannot fork.
  int render_processes = 0;
  void Check() const;
};

class SceneRenderer {
 public:
  // Builds the scene and the GL context. Throws InputError naming the file for a missing
  // scene folder, a broken mesh or a missing texture.
  SceneRenderer(const RendererOptions& options, const RoadGeometry& road);
  // The same with the road geometry built by build_road on this thread, while the render lanes
  // make their contexts and the scene's mesh files load (they do not need the road).
  SceneRenderer(const RendererOptions& options, const std::function<RoadGeometry()>& build_road);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // One exposure: the sub-frame poses spread over the open shutter (1 = no blur) are rendered
  // and averaged in linear light, then lighting gain, noise and quantisation are applied.
  // frame_index seeds the per-frame noise so that output is deterministic.
  cv::Mat RenderExposure(const std::vector<Rigid3d>& world_from_cam_subframes, int64_t frame_index);

  // Rolling shutter: the rows are split into B equal bands, top to bottom (band b covers rows
  // [b*H/B, (b+1)*H/B)); band b is exposed with its own sub-frame poses, which the caller takes
  // at that band's row time (e.g. t_row = t_first_row + row * line_delay). One band per row is
  // exact and slow (geometry is drawn once per band); 16-32 bands are a good compromise.
  cv::Mat RenderRollingShutter(const std::vector<std::vector<Rigid3d>>& world_from_cam_per_band,
                               int64_t frame_index);

  // Pipelined exposures: SubmitExposure queues frame `frame_index` and returns before it is
  // drawn (grey output: llvmpipe's rasteriser threads draw it while the caller goes on);
  // RetrieveExposure returns the oldest submitted frame. At most kMaxInFlight in flight. A sequence
  // of Submit/Retrieve calls gives the same bytes as RenderExposure on the same frames in the same
  // order (the auto-exposure gain is applied at read-back, from the frames before). Do not mix with
  // the other Render calls while frames are in flight.
  // Two per lane: a lane queues its next frame while it still draws or reads back the last.
  static constexpr int kLanes = 2;  // render lanes (GL contexts on threads of their own)
  static constexpr int kMaxInFlight = 2 * kLanes;
  void SubmitExposure(const std::vector<Rigid3d>& world_from_cam_subframes, int64_t frame_index);
  cv::Mat RetrieveExposure();
  int exposures_in_flight() const;

  // Metric depth along the optical axis (CV_32F, metres, 0 where nothing was hit).
  cv::Mat RenderDepth(const Rigid3d& world_from_cam);

  const RendererOptions& options() const { return options_; }
  // Gain applied to the last exposure (auto exposure at night).
  float last_gain() const { return last_gain_; }
  // Suggested multiplier of camera.exposure_ms for the conditions (2 at night: longer
  // exposure, more blur, as a real camera's auto exposure does; 1 by day).
  double exposure_factor() const;
  // Sub-frames actually rendered for the last exposure (see max_subframe_step_px).
  int last_subframes() const { return last_subframes_; }
  // Scene / blur / sensor time summed over every exposure so far (gl_renderer.h).
  const RenderTimings& timings() const;
  // Worker processes in use (render_processes, or 0 after a fall-back) and their CPU time.
  int render_processes() const;
  double render_processes_cpu_seconds() const;
  // Linear radiance of an exposure before gain and noise, CV_32FC3 RGB (tests).
  cv::Mat RenderLinear(const std::vector<Rigid3d>& world_from_cam_subframes, int64_t frame_index);

 private:
  SceneRenderer(const RendererOptions& options, const std::function<RoadGeometry()>& build_road,
                const RoadGeometry* given_road);
  cv::Mat RenderBands(const std::vector<std::vector<Rigid3d>>& bands, int64_t frame_index);
  // Thins each band's sub-frames (max_subframe_step_px); meters the first frame's gain.
  std::vector<std::vector<Rigid3d>> PrepareBands(const std::vector<std::vector<Rigid3d>>& bands,
                                                 double time_s);
  SensorSettings SensorFor(int64_t frame_index);
  void UpdateAutoExposure(const cv::Mat& img, const SensorSettings& s);

  struct Impl;
  RendererOptions options_;
  std::unique_ptr<Impl> impl_;
  float last_gain_ = 1.0f;
  int last_subframes_ = 0;
};

}  // namespace abslam::sim
