// Internal to sim/render: the state behind GlRenderer (gl_renderer.h) and its draw passes,
// defined in gl_passes.cc, shared by gl_renderer.cc (entry points, read-back) and gl_upload.cc
// (scene upload and batching). Not part of the module's interface; world frame metres, OpenCV
// pixel convention as in gl_shaders.h.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

#include "sim/render/closed_surfaces.h"
#include "sim/render/gl_context.h"
#include "sim/render/gl_renderer.h"
#include "sim/render/gl_setup.h"
#include "sim/render/gl_shaders.h"
#include "sim/render/gl_util.h"

namespace abslam::sim {
namespace render_detail {

inline Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

constexpr float kCellM = 32.f;

struct Batch {
  int material = 0;
  int rank = 0;       // draw rank of the material (Material::draw_order, then index)
  bool cull = false;  // closed surfaces (closed_surfaces.h): back faces culled
  int64_t cell = 0;
  int lod_group = -1, lod_level = 0, lod_count = 1;  // Mesh::lod_group / lod_level / lod_count
  GLsizei first_index = 0;                           // in indices
  GLsizei count = 0;
  Eigen::Vector3f lo, hi;  // bounding box, world
};

struct DrawItem {
  int rank;   // material draw rank
  bool cull;  // closed surface, back faces culled
  int batch;
};

constexpr double kNearM = 0.05;
constexpr double kFarM = 1500.0;
constexpr int kMaxPointLights = 4;
constexpr int kAeDownsample = 8;
constexpr int kMaxGather = 16;     // sub-frames the reprojection blur traces
constexpr float kSkyDipDeg = 3.f;  // the sky pass covers rays at most this far below level
// The sun's shadow map: a square of 2 x kShadowHalfM on a side (8.8 cm texels) centred
// kShadowAheadM ahead of the camera, kShadowDepthM deep either way along the sun's rays.
constexpr int kShadowMapPx = 1024;
constexpr float kShadowHalfM = 45.f;
constexpr float kShadowAheadM = 35.f;
constexpr float kShadowDepthM = 200.f;

}  // namespace render_detail

// The CPU half of an upload (GlRenderer::Prepare), shared by renderers of one scene.
struct PreparedScene {
  std::vector<Material> materials;
  std::vector<gl::PreparedTexture> textures;
  std::vector<float> vertices;    // position, normal, uv per vertex
  std::vector<uint32_t> indices;  // grouped as the batches
  std::vector<render_detail::Batch> batches;
  std::vector<Eigen::Vector3f> group_lo, group_hi;  // LOD groups: bounding box of level 0
  std::vector<float> lod_distance_m;
  int triangle_count = 0;  // at level 0
};

struct GlRenderer::Impl {
  PinholeCamera camera;
  bool grey;
  OffscreenContext context;
  int w, h;
  GLuint vao = 0, vbo = 0, ibo = 0, empty_vao = 0;
  GLuint particle_vao = 0, particle_vbo = 0, noise_tex = 0;
  GLsizei particle_vertices = 0;
  gl::Programs programs;
  gl::Targets targets;
  gl::ShadowMap shadow_map;           // made on the first shadowed sub-frame
  Eigen::Matrix4f shadow_from_world;  // world -> shadow map texture coordinates and depth
  GLuint last_tex = 0;                // float texture holding the last linear exposure
  std::vector<render_detail::Batch> batches;
  // Level-of-detail groups: bounding box of level 0, and the level drawn this frame.
  std::vector<Eigen::Vector3f> group_lo, group_hi;
  std::vector<int> group_level;
  std::vector<float> lod_distance_m;
  std::vector<render_detail::DrawItem> draw_items;  // per-frame scratch of DrawScene
  std::vector<GLsizei> draw_counts;
  std::vector<const void*> draw_offsets;
  std::vector<Material> materials;
  std::vector<GLuint> textures;
  Appearance appearance;
  std::vector<PointLight> lamps;
  Eigen::Matrix4d projection;
  float max_distance_m = 400.f;
  SensorSettings sensor;
  RenderTimings timings;
  std::chrono::steady_clock::time_point mark;  // start of the current timed stage

  // Closes the current stage into *into; with finish, after the GL work queued so far is done.
  void Lap(double* into, bool finish);
  Impl(const PinholeCamera& cam, bool grey_output);

  // Colour uniform: luminance in grey mode, linear RGB otherwise.
  void SetColor(GLint loc, const Eigen::Vector3f& c) const;
  ~Impl();

  void UploadParticles();
  void SetSensor(gl::Uniforms& u);

  void SetSpots(gl::Uniforms& u, const Rigid3d& world_from_cam, bool with_range) const;
  void SetLights(gl::Uniforms& u, const Rigid3d& world_from_cam);

  // Visible batches in draw order: by material rank (ground last, for early depth
  // rejection), culled ones first, then in index-buffer order so that neighbouring cells merge
  // into one range. (llvmpipe gains nothing from ordering near to far across materials.)
  void VisibleBatches(const Eigen::Matrix4f& clip_from_world, const Eigen::Vector3f& cam_pos,
                      std::vector<render_detail::DrawItem>* items);

  void DrawScene(const Rigid3d& world_from_cam, const Eigen::Matrix4f& clip_from_world,
                 bool depth_only, bool fused);
  void SetFullscreen(gl::Uniforms& u, const Rigid3d& world_from_cam);

  void DrawSky(const Rigid3d& world_from_cam, bool fused);

  void DrawParticles(const Rigid3d& world_from_cam, const Eigen::Matrix4f& clip_from_world,
                     double time_s, bool fused);

  // The sun's depth over the shadow map's square for a camera at world_from_cam (the square
  // follows the camera in whole texels, so still surfaces keep their shadow edges).
  void DrawShadowMap(const Rigid3d& world_from_cam);

  // One sub-frame into `target`: linear radiance, or the final sensor value when fused.
  void RenderSubframe(const Rigid3d& world_from_cam, double time_s, const gl::ColorTarget& target,
                      bool fused);
  void RenderLinear(const std::vector<Rigid3d>& poses, double time_s);

  void DrawExposure(const std::vector<Rigid3d>& poses, double time_s, bool reproject, int row0,
                    int row1);

  // Traces every sub-frame back into the rendered middle pose (kGatherFragment) and encodes.
  void Gather(const std::vector<Rigid3d>& poses, const gl::ColorTarget& out, bool fused);

  // Grey: linear luminance of the last exposure; the read-back closes the blur stage.
  // Into `out` (w x h floats) when given, else into a new CV_32F image.
  cv::Mat ReadLinearGrey(float* out = nullptr);

  void DrawBands(const std::vector<std::vector<Rigid3d>>& poses_per_band, double time_s,
                 bool reproject);

  // Read-back closes the blur stage (the scene stage was closed after its draws).
  cv::Mat ReadOutput();
};

}  // namespace abslam::sim
