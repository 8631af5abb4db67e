// GlRenderer's entry points: appearance, exposures, row bands, linear and depth read-back. The
// draw passes themselves (scene batches in frustum- and distance-culled cells, sky, particles,
// exposure blur by accumulation or reprojection gather) are GlRenderer::Impl in
// gl_renderer_impl.h; scene upload is gl_upload.cc; shader variants, render targets and
// textures are set up in gl_setup.cc.
#include "sim/render/gl_renderer.h"

#include "sim/render/gl_renderer_impl.h"

namespace abslam::sim {

using gl::ColorTarget;
using gl::Program;
using render_detail::kAeDownsample;
using render_detail::ToFloat;

Eigen::Matrix4d ProjectionFromPinhole(const PinholeCamera& camera, double near_m, double far_m) {
  const double w = camera.width, h = camera.height;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * camera.fx / w;
  p(0, 2) = 2.0 * (camera.cx + 0.5) / w - 1.0;
  p(1, 1) = 2.0 * camera.fy / h;
  p(1, 2) = 2.0 * (camera.cy + 0.5) / h - 1.0;
  p(2, 2) = (far_m + near_m) / (far_m - near_m);
  p(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  p(3, 2) = 1.0;
  return p;
}

GlRenderer::GlRenderer(const PinholeCamera& camera, bool grey)
    : impl_(std::make_unique<Impl>(camera, grey)) {}
GlRenderer::~GlRenderer() = default;

void GlRenderer::SetAppearance(const Appearance& appearance) {
  Impl& d = *impl_;
  d.context.MakeCurrent();
  d.appearance = appearance;
  const bool wet = appearance.weather.wetness > 0.f, snow = appearance.weather.snow_cover > 0.f;
  const bool shadows = appearance.sun_shadows && !appearance.night;
  if (appearance.night != d.programs.night || wet != d.programs.wet || snow != d.programs.snow ||
      shadows != d.programs.shadows) {
    d.programs.SetConditions(appearance.night, wet, snow, shadows);
  }
  d.UploadParticles();
}

const RenderTimings& GlRenderer::timings() const { return impl_->timings; }

void GlRenderer::SetLamps(const std::vector<PointLight>& lamps) { impl_->lamps = lamps; }

void GlRenderer::Impl::DrawExposure(const std::vector<Rigid3d>& poses, double time_s,
                                    bool reproject, int row0, int row1) {
  // Grey: linear radiance into targets.out_linear, the sensor runs on the CPU after read-back (once
  // per pixel; per fragment it cost a third of the frame on llvmpipe). Colour: the GLSL
  // sensor writes 8-bit values.
  const bool cpu_sensor = grey;
  const ColorTarget& out = cpu_sensor ? targets.out_linear : targets.out_rgba;
  // Rows [row0, row1) only (GL row = image row). The reprojection reads neighbours: its
  // rendered frame covers a margin of rows around the band.
  const bool band = row0 > 0 || row1 < h;
  const int margin = reproject ? 48 : 0;
  auto scissor = [&](int extra) {
    if (!band) return;
    glEnable(GL_SCISSOR_TEST);
    const int r0 = std::max(0, row0 - extra), r1 = std::min(h, row1 + extra);
    glScissor(0, r0, w, r1 - r0);
  };
  if (poses.size() == 1) {
    scissor(0);
    // One pass: scene, sky and particles write the output value.
    RenderSubframe(poses[0], time_s, out, !cpu_sensor);
    ++timings.subframes;
    // No glFinish: the read-back waits for the rasteriser anyway (and that wait is then timed
    // as read-back); the finish cost the render lanes ~0.2 ms CPU per frame.
    Lap(&timings.scene_s, false);
    last_tex = 0;
  } else if (reproject) {
    scissor(margin);
    RenderSubframe(poses[poses.size() / 2], time_s, targets.scene, false);
    ++timings.subframes;
    Lap(&timings.scene_s, true);
    last_tex = targets.scene.tex;
    scissor(0);
    Gather(poses, out, !cpu_sensor);
  } else {
    scissor(0);
    RenderLinear(poses, time_s);
    glBindFramebuffer(GL_FRAMEBUFFER, out.fbo);
    glViewport(0, 0, w, h);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    Program& prog =
        cpu_sensor ? programs.accum : programs.resolve;  // linear copy, or the GLSL sensor
    prog.Use();
    glUniform1i(prog.u["u_src"], 0);
    if (cpu_sensor) {
      glUniform1f(prog.u["u_weight"], 1.0f);
    } else {
      SetSensor(prog.u);
    }
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, noise_tex);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, last_tex);
    glBindVertexArray(empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glDisable(GL_SCISSOR_TEST);
}

cv::Mat GlRenderer::RenderExposure(const std::vector<Rigid3d>& world_from_cam, double time_s,
                                   const SensorSettings& sensor, bool reproject) {
  return RenderRows({world_from_cam}, time_s, sensor, reproject);
}

cv::Mat GlRenderer::RenderRows(const std::vector<std::vector<Rigid3d>>& poses_per_band,
                               double time_s, const SensorSettings& sensor, bool reproject) {
  Impl& d = *impl_;
  d.sensor = sensor;
  d.DrawBands(poses_per_band, time_s, reproject);
  return d.ReadOutput();
}

cv::Mat GlRenderer::RenderRowsLinear(const std::vector<std::vector<Rigid3d>>& poses_per_band,
                                     double time_s, bool reproject) {
  Impl& d = *impl_;
  if (!d.grey) throw std::logic_error("RenderRowsLinear: grey renderers only");
  d.DrawBands(poses_per_band, time_s, reproject);
  return d.ReadLinearGrey();
}

void GlRenderer::RenderRowsLinear(const std::vector<std::vector<Rigid3d>>& poses_per_band,
                                  double time_s, bool reproject, float* out) {
  Impl& d = *impl_;
  if (!d.grey) throw std::logic_error("RenderRowsLinear: grey renderers only");
  d.DrawBands(poses_per_band, time_s, reproject);
  d.ReadLinearGrey(out);
}

RenderTimings& RenderTimings::operator+=(const RenderTimings& o) {
  scene_s += o.scene_s;
  blur_s += o.blur_s;
  sensor_s += o.sensor_s;
  exposures += o.exposures;
  subframes += o.subframes;
  triangles += o.triangles;
  return *this;
}

void GlRenderer::RenderLinear(const std::vector<Rigid3d>& world_from_cam, double time_s) {
  Impl& d = *impl_;
  if (world_from_cam.empty()) throw std::invalid_argument("RenderLinear: no sub-frame poses");
  d.context.MakeCurrent();
  d.mark = std::chrono::steady_clock::now();
  d.RenderLinear(world_from_cam, time_s);
}

float GlRenderer::MeanLuminance() {
  Impl& d = *impl_;
  d.context.MakeCurrent();
  if (d.last_tex == 0) return 0.f;
  const int aw = std::max(1, d.w / kAeDownsample), ah = std::max(1, d.h / kAeDownsample);
  const GLuint src_fbo =
      d.last_tex == d.targets.accum.tex ? d.targets.accum.fbo : d.targets.scene.fbo;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, src_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, d.targets.ae.fbo);
  glBlitFramebuffer(0, 0, d.w, d.h, 0, 0, aw, ah, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, d.targets.ae.fbo);
  std::vector<float> px(static_cast<size_t>(aw) * ah * 4);
  glReadPixels(0, 0, aw, ah, GL_RGBA, GL_FLOAT, px.data());
  double sum = 0;
  for (size_t i = 0; i < px.size(); i += 4) {
    sum += d.grey ? px[i] : 0.2126 * px[i] + 0.7152 * px[i + 1] + 0.0722 * px[i + 2];
  }
  return static_cast<float>(sum / (static_cast<double>(aw) * ah));
}

cv::Mat GlRenderer::ReadLinear() {
  Impl& d = *impl_;
  d.context.MakeCurrent();
  cv::Mat img(d.h, d.w, CV_32FC3, cv::Scalar::all(0));
  if (d.last_tex == 0) return img;
  const GLuint fbo = d.last_tex == d.targets.accum.tex ? d.targets.accum.fbo : d.targets.scene.fbo;
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  if (d.grey) {
    cv::Mat y(d.h, d.w, CV_32F);
    glReadPixels(0, 0, d.w, d.h, GL_RED, GL_FLOAT, y.data);
    cv::merge(std::vector<cv::Mat>{y, y, y}, img);
    return img;
  }
  glReadPixels(0, 0, d.w, d.h, GL_RGB, GL_FLOAT, img.data);
  return img;
}

cv::Mat GlRenderer::RenderDepth(const Rigid3d& world_from_cam) {
  Impl& d = *impl_;
  d.context.MakeCurrent();
  const Eigen::Matrix4f clip_from_world =
      ToFloat(d.projection * world_from_cam.Inverse().ToMatrix());
  glBindFramebuffer(GL_FRAMEBUFFER, d.targets.depth.fbo);
  glViewport(0, 0, d.w, d.h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  d.DrawScene(world_from_cam, clip_from_world, true, false);
  cv::Mat depth(d.h, d.w, CV_32F);
  glReadPixels(0, 0, d.w, d.h, GL_RED, GL_FLOAT, depth.data);
  return depth;
}

}  // namespace abslam::sim
