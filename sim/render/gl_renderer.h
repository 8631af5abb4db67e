// OpenGL part of the renderer: uploads a SceneGeometry once, renders sub-frames in linear
// light into float targets, accumulates them (exposure blur) and resolves to 8-bit images with
// gain, vignetting and sensor noise. Poses are world_from_cam (world z up, camera x right,
// y down, z forward); pixels follow OpenCV (centre of the top-left pixel at (0, 0)).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/render/appearance.h"
#include "sim/render/render_types.h"
#include "sim/render/sensor_encode.h"
#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam::sim {

struct PreparedScene;  // internal (gl_renderer_impl.h)

// Clip-from-camera matrix for an OpenCV pinhole: window = (u + 0.5, v + 0.5), w = z.
Eigen::Matrix4d ProjectionFromPinhole(const PinholeCamera& camera, double near_m, double far_m);

// Where exposure time goes, summed over frames (wall seconds of the calling thread, which
// waits for llvmpipe's rasteriser threads): drawing the scene sub-frames, blurring them
// (reprojection gather or accumulation, read-back included), and the CPU sensor model.
struct RenderTimings {
  double scene_s = 0.0, blur_s = 0.0, sensor_s = 0.0;
  int64_t exposures = 0, subframes = 0;  // rendered sub-frames (reprojection: 1 per exposure)
  int64_t triangles = 0;                 // submitted to GL after culling, over all sub-frames
  RenderTimings& operator+=(const RenderTimings& o);
};

class GlRenderer {
 public:
  // Creates the OSMesa context at the camera resolution. grey: 8-bit luminance output and
  // single-channel shading (about 3x cheaper); else BGR.
  GlRenderer(const PinholeCamera& camera, bool grey);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Uploads geometry, materials and textures once (merged by material into one buffer).
  void Upload(const SceneGeometry& scene);
  // The same in two halves: Prepare (no GL, any thread) once for every renderer of a scene,
  // then Upload of the result on each.
  static std::shared_ptr<const PreparedScene> Prepare(const SceneGeometry& scene, bool grey);
  void Upload(const PreparedScene& prepared);
  static int TriangleCount(const PreparedScene& prepared);  // at the finest level of detail
  void SetAppearance(const Appearance& appearance);
  // Street lamps: the renderer uses the few nearest to each sub-frame's camera.
  void SetLamps(const std::vector<PointLight>& lamps);

  // One exposure to 8 bits (CV_8UC1 grey or CV_8UC3 BGR). One pose: a single fused pass that
  // writes sensor values directly. Several: every sub-frame rendered and averaged in linear
  // light (float targets), then gain, noise and encoding in a resolve pass; or, with
  // reproject, the middle pose rendered once and each sub-frame traced back into it through
  // its depth (up to 16 sub-frames, ~5x cheaper). time_s moves rain and snow.
  cv::Mat RenderExposure(const std::vector<Rigid3d>& world_from_cam, double time_s,
                         const SensorSettings& sensor, bool reproject = false);
  // Rolling shutter: the image split into equal bands of rows, top to bottom; band b is
  // exposed with its own sub-frame poses (rows [b*H/B, (b+1)*H/B)).
  cv::Mat RenderRows(const std::vector<std::vector<Rigid3d>>& poses_per_band, double time_s,
                     const SensorSettings& sensor, bool reproject = false);
  // Grey renderers: the exposure of RenderRows before the sensor model, linear luminance
  // (CV_32F); EncodeSensorGrey (sensor_encode.h) turns it into RenderRows' bytes.
  cv::Mat RenderRowsLinear(const std::vector<std::vector<Rigid3d>>& poses_per_band, double time_s,
                           bool reproject = false);
  // The same read back into `out`: width x height floats, row 0 first (shared memory).
  void RenderRowsLinear(const std::vector<std::vector<Rigid3d>>& poses_per_band, double time_s,
                        bool reproject, float* out);
  // The same exposure in linear light only (metering, tests); read it with ReadLinear.
  void RenderLinear(const std::vector<Rigid3d>& world_from_cam, double time_s);
  // Mean linear luminance of the last RenderLinear (from a 1/8 downsample).
  float MeanLuminance();
  // Linear radiance of the last RenderLinear, CV_32FC3 RGB.
  cv::Mat ReadLinear();
  // Metric z in the camera frame, CV_32F, 0 where only sky was seen.
  cv::Mat RenderDepth(const Rigid3d& world_from_cam);

  int triangle_count() const { return triangle_count_; }
  const RenderTimings& timings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int triangle_count_ = 0;
};

}  // namespace abslam::sim
