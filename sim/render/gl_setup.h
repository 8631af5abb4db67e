// Set-up half of GlRenderer (internal to sim/render): the compiled shader variants, the
// render targets at image size, the sensor noise texture and scene texture upload. Draw
// passes live in gl_renderer.cc. Needs a current GL context (gl_context.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/render/gl_util.h"
#include "sim/render/render_types.h"

namespace abslam::sim::gl {

// A shader program compiled and linked on first use (most variants are never drawn with in a
// run, and each costs the GLSL compiler milliseconds per render lane).
struct Program {
  GLuint id = 0;  // 0 until the first Use
  Uniforms u;     // valid after Use
  void Make(const std::string& defines, const char* vs, const char* fs);
  GLuint Use();  // compiles if needed, glUseProgram, returns id

 private:
  std::string defines_;
  const char* vs_ = nullptr;
  const char* fs_ = nullptr;
};

// Every shader variant the renderer draws with (defines: gl_shaders.h). Scene, sky and
// particle programs depend on the conditions and are rebuilt by SetConditions.
struct Programs {
  explicit Programs(bool grey);  // day, dry, no snow
  ~Programs();
  Programs(const Programs&) = delete;
  Programs& operator=(const Programs&) = delete;

  void SetConditions(bool night, bool wet, bool snow, bool shadows);
  // The reprojection gather for up to `count` taps; fused: writes 8-bit sensor values.
  Program& Gather(int count, bool fused);

  std::string base;             // "#define GREY 1\n" for grey output, else empty
  Program scene[2][2];          // [fused][alpha test]
  Program sky[2], particle[2];  // [fused]
  Program accum, resolve, depth;
  bool night = false, wet = false, snow = false, shadows = false;

 private:
  std::map<int, Program> gather_;  // by 2 * count + fused, compiled on first use
};

// Render targets of one image size. Grey output renders linear radiance into out_linear (the
// CPU applies the sensor); colour output gets 8-bit values from the GLSL sensor in out_rgba.
struct Targets {
  Targets(int w, int h, bool grey, int ae_downsample);
  ~Targets();
  Targets(const Targets&) = delete;
  Targets& operator=(const Targets&) = delete;

  ColorTarget scene;       // one linear sub-frame; sampleable depth for the reprojection
  ColorTarget accum;       // sum of sub-frames (float)
  ColorTarget out_linear;  // grey: final linear exposure, read back
  ColorTarget out_rgba;    // colour: final 8-bit exposure, read back
  ColorTarget depth;       // metric z (RenderDepth)
  ColorTarget ae;          // downsampled exposure for auto-exposure metering
};

// The sun's shadow map: a square depth texture (compare mode, bilinear: 2x2 percentage-closer
// filtering; outside it everything is lit), made on first use.
struct ShadowMap {
  ~ShadowMap();
  void Make(int size);
  int size = 0;
  GLuint fbo = 0, depth_tex = 0;
};

// The sensor's standard normal table (sensor_encode.h) as an RG8 snorm texture.
GLuint MakeNoiseTexture();

// A scene texture ready for upload, made without GL (so once for every renderer). Grey: sqrt of
// linear luminance in 8 bits (the shader squares it) plus alpha when the texture has any, with
// its mipmap chain (2 x 2 box averages of the stored values); colour: sRGB8 alpha, level 0
// only (GL makes the mipmaps).
struct PreparedTexture {
  int width = 0, height = 0;
  GLenum internal_format = 0, format = 0;
  std::vector<std::vector<uint8_t>> levels;
};
PreparedTexture PrepareTexture(const Texture& texture, bool grey);

// A mipmapped, repeating scene texture.
GLuint UploadTexture(const PreparedTexture& texture);

}  // namespace abslam::sim::gl
