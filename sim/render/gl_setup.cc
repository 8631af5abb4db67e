#include "sim/render/gl_setup.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/render/gl_shaders.h"
#include "sim/render/sensor_encode.h"

namespace abslam::sim::gl {

void Program::Make(const std::string& defines, const char* vs, const char* fs) {
  if (id) glDeleteProgram(id);
  id = 0;
  u = Uniforms();
  defines_ = defines;
  vs_ = vs;
  fs_ = fs;
}

GLuint Program::Use() {
  if (id == 0) {
    id = Link(defines_, vs_, fs_);
    u = Uniforms(id);
  }
  glUseProgram(id);
  return id;
}

Programs::Programs(bool grey) : base(grey ? "#define GREY 1\n" : "") {
  SetConditions(false, false, false, false);
  accum.Make(base, shaders::kFullscreenVertex, shaders::kAccumulateFragment);
  resolve.Make(base, shaders::kFullscreenVertex, shaders::kResolveFragment);
  depth.Make(base, shaders::kDepthVertex, shaders::kDepthFragment);
}

Programs::~Programs() {
  for (Program* p : {&scene[0][0], &scene[0][1], &scene[1][0], &scene[1][1], &sky[0], &sky[1],
                     &particle[0], &particle[1], &accum, &resolve, &depth}) {
    glDeleteProgram(p->id);
  }
  for (auto& [key, p] : gather_) glDeleteProgram(p.id);
}

void Programs::SetConditions(bool night_lights, bool wet_road, bool snow_cover, bool sun_shadows) {
  const std::string lights = base + (night_lights ? "#define PIXEL_LIGHTS 1\n" : "") +
                             (wet_road ? "#define WET 1\n" : "") +
                             (snow_cover ? "#define SNOW 1\n" : "") +
                             (sun_shadows ? "#define SHADOWS 1\n" : "");
  for (int fused = 0; fused < 2; ++fused) {
    const std::string f = fused ? "#define FUSED 1\n" : "";
    for (int alpha = 0; alpha < 2; ++alpha) {
      const std::string a = alpha ? "#define ALPHA_TEST 1\n" : "";
      scene[fused][alpha].Make(lights + f + a, shaders::kSceneVertex, shaders::kSceneFragment);
    }
    sky[fused].Make(base + f + "#define SKY_CLIP 1\n", shaders::kFullscreenVertex,
                    shaders::kSkyFragment);
    particle[fused].Make(base + f, shaders::kParticleVertex, shaders::kParticleFragment);
  }
  night = night_lights;
  wet = wet_road;
  snow = snow_cover;
  shadows = sun_shadows;
}

ShadowMap::~ShadowMap() {
  if (fbo) glDeleteFramebuffers(1, &fbo);
  if (depth_tex) glDeleteTextures(1, &depth_tex);
}

void ShadowMap::Make(int n) {
  size = n;
  glGenTextures(1, &depth_tex);
  glBindTexture(GL_TEXTURE_2D, depth_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, n, n, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
               nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
  const float lit[4] = {1.f, 1.f, 1.f, 1.f};
  glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, lit);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth_tex, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("render: shadow map framebuffer incomplete");
  }
}

Program& Programs::Gather(int count, bool fused) {
  Program& prog = gather_[2 * count + (fused ? 1 : 0)];
  if (prog.id == 0) {
    prog.Make(base + (fused ? "#define FUSED 1\n" : "") + "#define GATHER_COUNT " +
                  std::to_string(count) + "\n",
              shaders::kFullscreenVertex, shaders::kGatherFragment);
  }
  return prog;
}

Targets::Targets(int w, int h, bool grey, int ae_downsample) {
  scene = MakeTarget(w, h, grey ? GL_R32F : GL_RGBA16F, GL_RGBA, GL_FLOAT, true, true);
  glBindTexture(GL_TEXTURE_2D, scene.tex);  // bilinear taps for the reprojection blur
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  accum = MakeTarget(w, h, grey ? GL_R32F : GL_RGBA32F, GL_RGBA, GL_FLOAT, false);
  if (grey) {
    out_linear = MakeTarget(w, h, GL_R32F, GL_RED, GL_FLOAT, true);
  } else {
    out_rgba = MakeTarget(w, h, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, true);
  }
  depth = MakeTarget(w, h, GL_R32F, GL_RED, GL_FLOAT, true);
  ae = MakeTarget(std::max(1, w / ae_downsample), std::max(1, h / ae_downsample), GL_RGBA32F,
                  GL_RGBA, GL_FLOAT, false);
}

Targets::~Targets() {
  for (ColorTarget* t : {&scene, &accum, &out_linear, &out_rgba, &depth, &ae}) {
    if (t->fbo) glDeleteFramebuffers(1, &t->fbo);
    if (t->tex) glDeleteTextures(1, &t->tex);
    if (t->depth_rb) glDeleteRenderbuffers(1, &t->depth_rb);
    if (t->depth_tex) glDeleteTextures(1, &t->depth_tex);
  }
}

GLuint MakeNoiseTexture() {
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RG8_SNORM, kNoiseWidth, kNoiseHeight, 0, GL_RG, GL_BYTE,
               NoiseTable().data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return tex;
}

namespace {

// Grey texels: sqrt of linear luminance in 8 bits, and the alpha when any texel is see-through.
// The mipmaps are computed on those one or two channels, then every level is stored as RGBA8
// (value, alpha or value, value, 255): llvmpipe samples 4 x 8-bit texels with fewer
// instructions than R8 or RG8 ones (the sampled values, and so the images, are the same), for
// 4x the texture memory per renderer (figures: docs/simulator.md).
PreparedTexture PrepareGrey(const Texture& t) {
  static const std::array<float, 256> lut = [] {
    std::array<float, 256> v{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      v[i] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return v;
  }();
  const size_t n = static_cast<size_t>(t.width) * t.height;
  bool has_alpha = false;
  for (size_t i = 0; i < n && !has_alpha; ++i) has_alpha = t.rgba[4 * i + 3] < 255;
  const int ch = has_alpha ? 2 : 1;
  PreparedTexture out;
  out.width = t.width;
  out.height = t.height;
  out.internal_format = GL_RGBA8;
  out.format = GL_RGBA;
  std::vector<uint8_t> data(n * ch);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = &t.rgba[4 * i];
    const float y = 0.2126f * lut[p[0]] + 0.7152f * lut[p[1]] + 0.0722f * lut[p[2]];
    data[ch * i] = static_cast<uint8_t>(std::lround(std::sqrt(y) * 255.f));
    if (has_alpha) data[2 * i + 1] = p[3];
  }
  out.levels.push_back(std::move(data));
  // Mipmaps: each texel the rounded mean of the (up to) 2 x 2 texels above it.
  for (int w = t.width, h = t.height; w > 1 || h > 1;) {
    const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
    const std::vector<uint8_t>& src = out.levels.back();
    std::vector<uint8_t> dst(static_cast<size_t>(nw) * nh * ch);
    for (int y = 0; y < nh; ++y) {
      const int y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
      for (int x = 0; x < nw; ++x) {
        const int x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
        for (int c = 0; c < ch; ++c) {
          const int sum = src[(size_t(y0) * w + x0) * ch + c] +
                          src[(size_t(y0) * w + x1) * ch + c] +
                          src[(size_t(y1) * w + x0) * ch + c] + src[(size_t(y1) * w + x1) * ch + c];
          dst[(size_t(y) * nw + x) * ch + c] = static_cast<uint8_t>((sum + 2) / 4);
        }
      }
    }
    out.levels.push_back(std::move(dst));
    w = nw;
    h = nh;
  }
  for (std::vector<uint8_t>& level : out.levels) {
    std::vector<uint8_t> rgba(level.size() / ch * 4);
    for (size_t i = 0, j = 0; i < level.size(); i += ch, j += 4) {
      rgba[j] = rgba[j + 2] = level[i];
      rgba[j + 1] = level[i + ch - 1];
      rgba[j + 3] = 255;
    }
    level = std::move(rgba);
  }
  return out;
}

}  // namespace

PreparedTexture PrepareTexture(const Texture& t, bool grey) {
  if (grey) return PrepareGrey(t);
  PreparedTexture out;
  out.width = t.width;
  out.height = t.height;
  out.internal_format = GL_SRGB8_ALPHA8;
  out.format = GL_RGBA;
  out.levels.push_back(t.rgba);
  return out;
}

GLuint UploadTexture(const PreparedTexture& t) {
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  for (size_t l = 0, w = size_t(t.width), h = size_t(t.height); l < t.levels.size(); ++l) {
    glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(l), static_cast<GLint>(t.internal_format),
                 static_cast<GLsizei>(w), static_cast<GLsizei>(h), 0, t.format, GL_UNSIGNED_BYTE,
                 t.levels[l].data());
    w = std::max<size_t>(1, w / 2);
    h = std::max<size_t>(1, h / 2);
  }
  if (t.levels.size() == 1) glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  return id;
}

}  // namespace abslam::sim::gl
