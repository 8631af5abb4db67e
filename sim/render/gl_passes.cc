// GlRenderer::Impl's draw passes (gl_renderer_impl.h): lights and sensor uniforms, scene batches
// in frustum- and distance-culled cells with level of detail, sky, particles, exposure blur by
// accumulation or by reprojection gather, row bands, the sun's shadow map, and the read-back.
// One file over 500 lines: every pass sets and reads the same GL state of Impl (programs,
// framebuffers, uniforms) in a fixed order, which reads best in one place.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "sim/render/gl_renderer_impl.h"

namespace abslam::sim {

using gl::BoxVisible;
using gl::ColorTarget;
using gl::Program;
using gl::SetVec3;
using gl::Uniforms;
using render_detail::Batch;
using render_detail::DrawItem;
using render_detail::kAeDownsample;
using render_detail::kFarM;
using render_detail::kMaxGather;
using render_detail::kMaxPointLights;
using render_detail::kNearM;
using render_detail::kSkyDipDeg;
using render_detail::ToFloat;

void GlRenderer::Impl::Lap(double* into, bool finish) {
  if (finish) glFinish();
  const auto now = std::chrono::steady_clock::now();
  *into += std::chrono::duration<double>(now - mark).count();
  mark = now;
}

GlRenderer::Impl::Impl(const PinholeCamera& cam, bool grey_output)
    : camera(cam),
      grey(grey_output),
      context(cam.width, cam.height),
      w(cam.width),
      h(cam.height),
      programs(grey_output),
      targets(cam.width, cam.height, grey_output, kAeDownsample) {
  projection = ProjectionFromPinhole(camera, kNearM, kFarM);
  glGenVertexArrays(1, &empty_vao);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glDisable(GL_CULL_FACE);
  // Counter-clockwise seen from outside in the world appears clockwise in the window: the
  // projection keeps image rows (y down) as GL rows.
  glFrontFace(GL_CW);
  glCullFace(GL_BACK);
  noise_tex = gl::MakeNoiseTexture();
}

void GlRenderer::Impl::SetColor(GLint loc, const Eigen::Vector3f& c) const {
  if (grey) {
    glUniform1f(loc, 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z());
  } else {
    glUniform3f(loc, c.x(), c.y(), c.z());
  }
}

GlRenderer::Impl::~Impl() {
  glDeleteBuffers(1, &vbo);
  glDeleteBuffers(1, &ibo);
  glDeleteBuffers(1, &particle_vbo);
  glDeleteVertexArrays(1, &vao);
  glDeleteVertexArrays(1, &empty_vao);
  glDeleteVertexArrays(1, &particle_vao);
  glDeleteTextures(1, &noise_tex);
  if (!textures.empty()) glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
}

void GlRenderer::Impl::UploadParticles() {
  particle_vertices = 0;
  if (appearance.weather.particles == ParticleKind::kNone || appearance.weather.particle_count <= 0)
    return;
  std::mt19937 rng(12345u);
  std::vector<float> data;
  const bool lines = appearance.weather.particles == ParticleKind::kRain;
  for (int i = 0; i < appearance.weather.particle_count; ++i) {
    const float x = rng() / 4294967296.f, y = rng() / 4294967296.f, z = rng() / 4294967296.f;
    for (int e = 0; e < (lines ? 2 : 1); ++e) data.insert(data.end(), {x, y, z, float(e)});
  }
  particle_vertices = static_cast<GLsizei>(data.size() / 4);
  if (particle_vao == 0) {
    glGenVertexArrays(1, &particle_vao);
    glGenBuffers(1, &particle_vbo);
  }
  glBindVertexArray(particle_vao);
  glBindBuffer(GL_ARRAY_BUFFER, particle_vbo);
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glBindVertexArray(0);
}

void GlRenderer::Impl::SetSensor(Uniforms& u) {
  const SensorSettings& s = sensor;
  glUniform1f(u["u_gain"], s.gain);
  glUniform1f(u["u_contrast"], s.contrast);
  glUniform1f(u["u_contrast_mean"], s.contrast_mean);
  glUniform1f(u["u_vignetting"], s.vignetting);
  glUniform2f(u["u_center"], float(camera.cx), float(camera.cy));
  const double r2 = std::pow(std::max(camera.cx, w - 1 - camera.cx), 2) +
                    std::pow(std::max(camera.cy, h - 1 - camera.cy), 2);
  glUniform1f(u["u_corner_r2"], static_cast<float>(r2));
  glUniform1f(u["u_inv_full_well"], s.full_well_electrons > 0 ? 1.f / s.full_well_electrons : 0.f);
  glUniform1f(u["u_read_sigma"], s.read_sigma);
  glUniform2i(u["u_noise_offset"], static_cast<int>(s.seed & (kNoiseWidth - 1)),
              static_cast<int>((s.seed >> 10) & (kNoiseHeight - 1)));
  glUniform1i(u["u_noise"], 1);
}

void GlRenderer::Impl::SetSpots(Uniforms& u, const Rigid3d& world_from_cam, bool with_range) const {
  const Lighting& l = appearance.lighting;
  const Eigen::Vector3f cam_pos = world_from_cam.translation.cast<float>();
  const Eigen::Matrix3f r = world_from_cam.RotationMatrix().cast<float>();
  const int num_spots = std::min<int>(2, static_cast<int>(l.spot_lights.size()));
  glUniform1i(u["u_num_spots"], num_spots);
  for (int i = 0; i < num_spots; ++i) {
    const SpotLight& s = l.spot_lights[i];
    const std::string idx = "[" + std::to_string(i) + "]";
    SetVec3(u[("u_spot_pos" + idx).c_str()], r * s.position_in_cam + cam_pos);
    SetVec3(u[("u_spot_dir" + idx).c_str()], (r * s.direction_in_cam).normalized());
    SetColor(u[("u_spot_color" + idx).c_str()], s.color);
    glUniform1f(u[("u_spot_cos" + idx).c_str()], s.cos_cutoff);
    if (with_range) glUniform1f(u[("u_spot_range" + idx).c_str()], s.range_m);
  }
}

void GlRenderer::Impl::SetLights(Uniforms& u, const Rigid3d& world_from_cam) {
  const Lighting& l = appearance.lighting;
  SetVec3(u["u_sun_dir"], l.sun_direction.normalized());
  SetColor(u["u_sun_color"], l.sun_color);
  SetColor(u["u_ambient"], l.sky.ambient);
  SetColor(u["u_fog_color"], l.sky.fog_color);
  glUniform1f(u["u_fog_density"], l.sky.fog_density);
  glUniform1f(u["u_wetness"], appearance.weather.wetness);
  glUniform1f(u["u_snow"], appearance.weather.snow_cover);
  const Eigen::Vector3f cam_pos = world_from_cam.translation.cast<float>();
  SetVec3(u["u_cam_pos"], cam_pos);
  if (programs.shadows) {
    glUniformMatrix4fv(u["u_shadow_from_world"], 1, GL_FALSE, shadow_from_world.data());
    glUniform1i(u["u_shadow"], 2);
  }
  if (!programs.night) return;
  SetSpots(u, world_from_cam, true);
  // The nearest lamps that lie in front of (or just behind) the camera.
  const Eigen::Vector3f forward = world_from_cam.RotationMatrix().col(2).cast<float>();
  std::vector<std::pair<float, int>> order;
  for (size_t i = 0; i < lamps.size(); ++i) {
    const Eigen::Vector3f d = lamps[i].position - cam_pos;
    if (d.dot(forward) < -lamps[i].range_m * 0.5f) continue;
    order.emplace_back(d.squaredNorm(), static_cast<int>(i));
  }
  const int num_points = std::min<int>(kMaxPointLights, static_cast<int>(order.size()));
  std::partial_sort(order.begin(), order.begin() + num_points, order.end());
  glUniform1i(u["u_num_points"], num_points);
  for (int i = 0; i < num_points; ++i) {
    const PointLight& p = lamps[order[i].second];
    const std::string idx = "[" + std::to_string(i) + "]";
    SetVec3(u[("u_point_pos" + idx).c_str()], p.position);
    SetColor(u[("u_point_color" + idx).c_str()], p.color);
    glUniform1f(u[("u_point_inv_range2" + idx).c_str()], 1.f / (p.range_m * p.range_m));
  }
}

void GlRenderer::Impl::VisibleBatches(const Eigen::Matrix4f& clip_from_world,
                                      const Eigen::Vector3f& cam_pos,
                                      std::vector<DrawItem>* items) {
  items->clear();
  for (size_t g = 0; g < group_level.size(); ++g) {
    const float d = (cam_pos.cwiseMax(group_lo[g]).cwiseMin(group_hi[g]) - cam_pos).norm();
    group_level[g] = static_cast<int>(
        std::upper_bound(lod_distance_m.begin(), lod_distance_m.end(), d) - lod_distance_m.begin());
  }
  for (size_t i = 0; i < batches.size(); ++i) {
    const Batch& b = batches[i];
    if (b.lod_group >= 0 && (group_level[b.lod_group] < b.lod_level ||
                             group_level[b.lod_group] >= b.lod_level + b.lod_count)) {
      continue;
    }
    if (!BoxVisible(clip_from_world, b.lo, b.hi, cam_pos, max_distance_m)) continue;
    items->push_back({b.rank, b.cull, static_cast<int>(i)});
  }
  std::sort(items->begin(), items->end(), [](const DrawItem& a, const DrawItem& b) {
    if (a.rank != b.rank) return a.rank < b.rank;
    if (a.cull != b.cull) return a.cull;
    return a.batch < b.batch;
  });
}

void GlRenderer::Impl::DrawScene(const Rigid3d& world_from_cam,
                                 const Eigen::Matrix4f& clip_from_world, bool depth_only,
                                 bool fused) {
  const Eigen::Vector3f cam_pos = world_from_cam.translation.cast<float>();
  glBindVertexArray(vao);
  VisibleBatches(clip_from_world, cam_pos, &draw_items);
  std::vector<GLsizei>& counts = draw_counts;
  std::vector<const void*>& offsets = draw_offsets;
  for (int pass = 0; pass < (depth_only ? 1 : 2); ++pass) {
    Program& prog = depth_only ? programs.depth : programs.scene[fused][pass];
    Uniforms& u = prog.u;
    bool used = false;
    for (size_t i = 0; i < draw_items.size();) {
      const int material = batches[draw_items[i].batch].material;
      const bool cull = draw_items[i].cull;
      GLsizei last_end = -1;
      counts.clear();
      offsets.clear();
      for (; i < draw_items.size() && batches[draw_items[i].batch].material == material &&
             draw_items[i].cull == cull;
           ++i) {
        const Batch& b = batches[draw_items[i].batch];
        if (!counts.empty() && last_end == b.first_index) {  // contiguous: extend the range
          counts.back() += b.count;
        } else {
          counts.push_back(b.count);
          offsets.push_back(reinterpret_cast<const void*>(sizeof(uint32_t) * b.first_index));
        }
        last_end = b.first_index + b.count;
      }
      const Material& m = materials[material];
      if (!depth_only && m.alpha_test != (pass == 1)) continue;
      if (!used) {
        prog.Use();
        glUniformMatrix4fv(u["u_clip_from_world"], 1, GL_FALSE, clip_from_world.data());
        if (depth_only) {
          SetVec3(u["u_cam_pos"], cam_pos);
          SetVec3(u["u_cam_z"], (world_from_cam.RotationMatrix().col(2)).cast<float>());
        } else {
          glUniform1i(u["u_tex"], 0);
          SetLights(u, world_from_cam);
          if (fused) SetSensor(u);
        }
        used = true;
      }
      if (!depth_only) {
        const bool has_tex = m.texture >= 0 && m.texture < static_cast<int>(textures.size());
        glUniform1i(u["u_has_tex"], has_tex);
        if (has_tex) glBindTexture(GL_TEXTURE_2D, textures[m.texture]);
        SetColor(u["u_base_color"], m.base_color);
        SetColor(u["u_emissive"], m.emissive);
        glUniform1f(u["u_specular"], m.specular);
        glUniform2f(u["u_uv_scale"], m.uv_scale.x(), m.uv_scale.y());
        glUniform1f(u["u_mat_snow"], m.snow_cover);
        glUniform1f(u["u_mat_wet"], m.wet_response);
        glUniform1i(u["u_double_sided"], m.double_sided);
      }
      if (cull) glEnable(GL_CULL_FACE);
      if (!depth_only) {
        for (GLsizei c : counts) timings.triangles += c / 3;
      }
      glMultiDrawElements(GL_TRIANGLES, counts.data(), GL_UNSIGNED_INT, offsets.data(),
                          static_cast<GLsizei>(counts.size()));
      if (cull) glDisable(GL_CULL_FACE);
    }
  }
}

void GlRenderer::Impl::SetFullscreen(Uniforms& u, const Rigid3d& world_from_cam) {
  const Eigen::Matrix3f r = world_from_cam.RotationMatrix().cast<float>();
  glUniformMatrix3fv(u["u_world_from_cam"], 1, GL_FALSE, r.data());
  glUniform4f(u["u_intrinsics"], float(camera.fx), float(camera.fy), float(camera.cx),
              float(camera.cy));
  glUniform2f(u["u_size"], float(w), float(h));
}

void GlRenderer::Impl::DrawSky(const Rigid3d& world_from_cam, bool fused) {
  const Lighting& l = appearance.lighting;
  Program& p = programs.sky[fused];
  p.Use();
  Uniforms& u = p.u;
  SetFullscreen(u, world_from_cam);
  SetVec3(u["u_sun_dir"], l.sun_direction.normalized());
  SetColor(u["u_sun_color"], l.sun_color);
  SetColor(u["u_zenith"], l.sky.zenith);
  SetColor(u["u_horizon"], l.sky.horizon);
  SetColor(u["u_fog_color"], l.sky.fog_color);
  glUniform1f(u["u_haze"], std::clamp(l.sky.fog_density * 35.f, 0.f, 0.9f));
  if (fused) SetSensor(u);
  // Sky can only show above the plane through the camera that dips kSkyDipDeg below the
  // horizon straight ahead (and less to the sides, 2.1 deg at the image edge of a 90 deg
  // view): every ray further down meets the ground within 1.75 m / tan(2.1 deg) = 48 m, and
  // the ground reaches at least 150 m from the route (sim/road). The band below the horizon
  // is then not rasterised (and depth-rejected) a second time for the sky.
  const Eigen::Vector3f forward = world_from_cam.RotationMatrix().col(2).cast<float>();
  const Eigen::Vector3f ahead(forward.x(), forward.y(), 0.f);
  const float dip = kSkyDipDeg * static_cast<float>(M_PI) / 180.f;
  const bool clip = ahead.norm() > 1e-3f;
  SetVec3(u["u_sky_normal"], clip ? Eigen::Vector3f(std::sin(dip) * ahead.normalized() +
                                                    std::cos(dip) * Eigen::Vector3f::UnitZ())
                                  : Eigen::Vector3f(0.f, 0.f, 0.f));
  glEnable(GL_CLIP_DISTANCE0);
  glBindVertexArray(empty_vao);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glDisable(GL_CLIP_DISTANCE0);
}

void GlRenderer::Impl::DrawParticles(const Rigid3d& world_from_cam,
                                     const Eigen::Matrix4f& clip_from_world, double time_s,
                                     bool fused) {
  if (particle_vertices == 0) return;
  const bool rain = appearance.weather.particles == ParticleKind::kRain;
  const Lighting& l = appearance.lighting;
  Program& p = programs.particle[fused];
  p.Use();
  Uniforms& u = p.u;
  glUniformMatrix4fv(u["u_clip_from_world"], 1, GL_FALSE, clip_from_world.data());
  SetVec3(u["u_cam_pos"], world_from_cam.translation.cast<float>());
  SetVec3(u["u_box"], rain ? Eigen::Vector3f(16.f, 16.f, 8.f) : Eigen::Vector3f(24.f, 24.f, 10.f));
  const float v = appearance.weather.particle_speed_mps;
  SetVec3(u["u_velocity"],
          rain ? Eigen::Vector3f(0.4f, 0.2f, -v) : Eigen::Vector3f(0.5f, 0.3f, -v));
  // Wrapped time keeps float precision over long runs.
  glUniform1f(u["u_time"], static_cast<float>(std::fmod(time_s, 1000.0)));
  glUniform1f(u["u_streak_s"], 0.035f);
  glUniform1f(u["u_point_px"], 0.025f);
  glUniform1f(u["u_fx"], static_cast<float>(camera.fx));
  SetColor(u["u_base"],
           (rain ? 0.9f : 1.0f) * (l.sky.ambient + 0.5f * l.sun_color) + 0.05f * l.sky.fog_color);
  glUniform1f(u["u_alpha"], rain ? 0.35f : 0.9f);
  SetSpots(u, world_from_cam, false);
  if (fused) SetSensor(u);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glDepthMask(GL_FALSE);
  glBindVertexArray(particle_vao);
  glDrawArrays(rain ? GL_LINES : GL_POINTS, 0, particle_vertices);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

void GlRenderer::Impl::DrawShadowMap(const Rigid3d& world_from_cam) {
  using render_detail::kShadowAheadM;
  using render_detail::kShadowDepthM;
  using render_detail::kShadowHalfM;
  using render_detail::kShadowMapPx;
  if (shadow_map.size == 0) shadow_map.Make(kShadowMapPx);
  // Light frame: z along the sun's rays, x and y across them.
  const Eigen::Vector3f along = -appearance.lighting.sun_direction.normalized();
  const Eigen::Vector3f ax = (std::abs(along.z()) < 0.999f ? along.cross(Eigen::Vector3f::UnitZ())
                                                           : Eigen::Vector3f::UnitX().eval())
                                 .normalized();
  const Eigen::Vector3f ay = along.cross(ax);
  Eigen::Vector3f ahead = world_from_cam.RotationMatrix().col(2).cast<float>();
  ahead.z() = 0.f;
  ahead = ahead.norm() > 1e-3f ? ahead.normalized() : Eigen::Vector3f::Zero();
  const Eigen::Vector3f centre = world_from_cam.translation.cast<float>() + kShadowAheadM * ahead;
  const float texel = 2.f * kShadowHalfM / kShadowMapPx;
  const float cx = std::round(ax.dot(centre) / texel) * texel;
  const float cy = std::round(ay.dot(centre) / texel) * texel;
  const float cz = along.dot(centre);
  Eigen::Matrix4f clip;
  clip << ax.x() / kShadowHalfM, ax.y() / kShadowHalfM, ax.z() / kShadowHalfM, -cx / kShadowHalfM,
      ay.x() / kShadowHalfM, ay.y() / kShadowHalfM, ay.z() / kShadowHalfM, -cy / kShadowHalfM,
      along.x() / kShadowDepthM, along.y() / kShadowDepthM, along.z() / kShadowDepthM,
      -cz / kShadowDepthM, 0.f, 0.f, 0.f, 1.f;
  Eigen::Matrix4f to_unit;  // clip [-1, 1] -> texture coordinates and depth [0, 1]
  to_unit << 0.5f, 0.f, 0.f, 0.5f, 0.f, 0.5f, 0.f, 0.5f, 0.f, 0.f, 0.5f, 0.5f, 0.f, 0.f, 0.f, 1.f;
  shadow_from_world = to_unit * clip;
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_map.fbo);
  glViewport(0, 0, kShadowMapPx, kShadowMapPx);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClear(GL_DEPTH_BUFFER_BIT);
  // Slope-scaled offset: a lit surface does not shadow itself (no acne at grazing sun).
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 4.f);
  DrawScene(world_from_cam, clip, true, false);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, shadow_map.depth_tex);
  glActiveTexture(GL_TEXTURE0);
}

void GlRenderer::Impl::RenderSubframe(const Rigid3d& world_from_cam, double time_s,
                                      const ColorTarget& target, bool fused) {
  const Eigen::Matrix4f clip_from_world = ToFloat(projection * world_from_cam.Inverse().ToMatrix());
  if (programs.shadows) DrawShadowMap(world_from_cam);
  glBindFramebuffer(GL_FRAMEBUFFER, target.fbo);
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  // The scene and the (clipped) sky cover every pixel in any scene with ground around the
  // camera; the colour clear keeps frames deterministic where a test scene has none.
  glClearColor(0.f, 0.f, 0.f, 0.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, noise_tex);
  glActiveTexture(GL_TEXTURE0);
  DrawScene(world_from_cam, clip_from_world, false, fused);
  DrawSky(world_from_cam, fused);
  DrawParticles(world_from_cam, clip_from_world, time_s, fused);
}

void GlRenderer::Impl::RenderLinear(const std::vector<Rigid3d>& poses, double time_s) {
  if (poses.size() == 1) {
    RenderSubframe(poses[0], time_s, targets.scene, false);
    last_tex = targets.scene.tex;
    return;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, targets.accum.fbo);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  const float weight = 1.0f / static_cast<float>(poses.size());
  for (const Rigid3d& pose : poses) {
    RenderSubframe(pose, time_s, targets.scene, false);
    ++timings.subframes;
    Lap(&timings.scene_s, true);
    glBindFramebuffer(GL_FRAMEBUFFER, targets.accum.fbo);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    programs.accum.Use();
    glUniform1f(programs.accum.u["u_weight"], weight);
    glUniform1i(programs.accum.u["u_src"], 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, targets.scene.tex);
    glBindVertexArray(empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisable(GL_BLEND);
    Lap(&timings.blur_s, true);
  }
  last_tex = targets.accum.tex;
}

void GlRenderer::Impl::Gather(const std::vector<Rigid3d>& poses, const ColorTarget& out,
                              bool fused) {
  const Rigid3d& mid = poses[poses.size() / 2];
  glBindFramebuffer(GL_FRAMEBUFFER, out.fbo);
  glViewport(0, 0, w, h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  const int count = std::min<int>(kMaxGather, static_cast<int>(poses.size()));
  Program& prog = programs.Gather(count, fused);
  prog.Use();
  Uniforms& u = prog.u;
  const Rigid3d mid_from_world = mid.Inverse();
  const size_t n = poses.size();
  for (int e = 0; e < 2; ++e) {
    const Rigid3d mid_from_sub = mid_from_world * poses[e == 0 ? 0 : n - 1];
    const Eigen::Matrix3f r = mid_from_sub.RotationMatrix().cast<float>();
    const std::string idx = "[" + std::to_string(e) + "]";
    glUniformMatrix3fv(u[("u_rot" + idx).c_str()], 1, GL_FALSE, r.data());
    SetVec3(u[("u_trans" + idx).c_str()], mid_from_sub.translation.cast<float>());
  }
  // Sub-frame parameters in [0, 1]; the rendered pose sits at tm.
  const size_t rendered = n / 2;  // index of the rendered (middle) sub-frame
  const double tm = double(rendered) / double(n - 1);
  glUniform1f(u["u_tm"], static_cast<float>(tm));
  glUniform3f(u["u_inv_denominators"], static_cast<float>(1.0 / tm),
              static_cast<float>(1.0 / (tm * (tm - 1.0))), static_cast<float>(1.0 / (1.0 - tm)));
  glUniform4f(u["u_intrinsics"], float(camera.fx), float(camera.fy), float(camera.cx),
              float(camera.cy));
  glUniform2f(u["u_size"], float(w), float(h));
  glUniform2f(u["u_near_far"], float(kNearM), float(kFarM));
  glUniform1i(u["u_src"], 0);
  glUniform1i(u["u_depth"], 2);
  if (fused) SetSensor(u);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, targets.scene.depth_tex);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, noise_tex);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, targets.scene.tex);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

cv::Mat GlRenderer::Impl::ReadLinearGrey(float* out) {
  glBindFramebuffer(GL_FRAMEBUFFER, targets.out_linear.fbo);
  cv::Mat linear = out != nullptr ? cv::Mat(h, w, CV_32F, out) : cv::Mat(h, w, CV_32F);
  glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, linear.data);
  Lap(&timings.blur_s, false);
  return linear;
}

void GlRenderer::Impl::DrawBands(const std::vector<std::vector<Rigid3d>>& poses_per_band,
                                 double time_s, bool reproject) {
  if (poses_per_band.empty()) throw std::invalid_argument("RenderRows: no bands");
  context.MakeCurrent();
  mark = std::chrono::steady_clock::now();
  ++timings.exposures;
  const int bands = static_cast<int>(poses_per_band.size());
  for (int b = 0; b < bands; ++b) {
    if (poses_per_band[b].empty()) {
      throw std::invalid_argument("RenderRows: band without poses");
    }
    DrawExposure(poses_per_band[b], time_s, reproject, b * h / bands, (b + 1) * h / bands);
  }
}

cv::Mat GlRenderer::Impl::ReadOutput() {
  if (grey) {
    const cv::Mat linear = ReadLinearGrey();
    cv::Mat img = EncodeSensorGrey(linear, sensor, camera.cx, camera.cy);
    Lap(&timings.sensor_s, false);
    return img;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, targets.out_rgba.fbo);
  cv::Mat img(h, w, CV_8UC4);
  glReadPixels(0, 0, w, h, GL_BGRA, GL_UNSIGNED_BYTE, img.data);
  Lap(&timings.blur_s, false);
  cv::Mat bgr(h, w, CV_8UC3);
  const int from_to[] = {0, 0, 1, 1, 2, 2};
  cv::mixChannels(&img, 1, &bgr, 1, from_to, 3);
  return bgr;
}

}  // namespace abslam::sim
