#include "sim/render/gl_util.h"

#include <stdexcept>

#include "sim/render/gl_shaders.h"

namespace abslam::sim::gl {
namespace {

GLuint Compile(GLenum type, const std::string& source) {
  GLuint shader = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(shader, 1, &src, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("render: shader compile failed: ") + log);
  }
  return shader;
}

}  // namespace

// Links a program from vertex and fragment bodies, each prefixed with the version, the
// defines and (for fragments) the sensor functions.
GLuint Link(const std::string& defines, const char* vs, const char* fs) {
  GLuint program = glCreateProgram();
  const std::string prefix = std::string(shaders::kVersion) + defines + shaders::kTypes;
  GLuint v = Compile(GL_VERTEX_SHADER, prefix + vs);
  GLuint f = Compile(GL_FRAGMENT_SHADER, prefix + shaders::kSensor + fs);
  glAttachShader(program, v);
  glAttachShader(program, f);
  glLinkProgram(program);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("render: program link failed: ") + log);
  }
  return program;
}

// True when the box is (at least partly) inside the view frustum and within max_dist_m.
bool BoxVisible(const Eigen::Matrix4f& clip_from_world, const Eigen::Vector3f& lo,
                const Eigen::Vector3f& hi, const Eigen::Vector3f& cam_pos, float max_dist_m) {
  const Eigen::Vector3f nearest = cam_pos.cwiseMax(lo).cwiseMin(hi);
  if ((nearest - cam_pos).squaredNorm() > max_dist_m * max_dist_m) return false;
  // Outside when all 8 corners are beyond one clip plane.
  int out[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector4f p(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                            k & 4 ? hi.z() : lo.z(), 1.f);
    const Eigen::Vector4f c = clip_from_world * p;
    out[0] += c.x() < -c.w();
    out[1] += c.x() > c.w();
    out[2] += c.y() < -c.w();
    out[3] += c.y() > c.w();
    out[4] += c.z() < -c.w();
    out[5] += c.z() > c.w();
  }
  for (int i = 0; i < 6; ++i) {
    if (out[i] == 8) return false;
  }
  return true;
}

ColorTarget MakeTarget(int w, int h, GLenum internal_format, GLenum format, GLenum type,
                       bool with_depth, bool depth_texture) {
  ColorTarget t;
  glGenTextures(1, &t.tex);
  glBindTexture(GL_TEXTURE_2D, t.tex);
  glTexImage2D(GL_TEXTURE_2D, 0, internal_format, w, h, 0, format, type, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenFramebuffers(1, &t.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.tex, 0);
  if (with_depth && depth_texture) {
    glGenTextures(1, &t.depth_tex);
    glBindTexture(GL_TEXTURE_2D, t.depth_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, w, h, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                 nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, t.depth_tex, 0);
  } else if (with_depth) {
    glGenRenderbuffers(1, &t.depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, t.depth_rb);
    // 32-bit float depth: as precise as 24-bit fixed point near the far plane, better near
    // the camera, and cheaper to test on llvmpipe (no packing with stencil bits).
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth_rb);
  }
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("render: framebuffer incomplete");
  }
  return t;
}

GLint Uniforms::operator[](const char* name) {
  auto it = cache_.find(name);
  if (it != cache_.end()) return it->second;
  const GLint loc = glGetUniformLocation(program_, name);
  cache_.emplace(name, loc);
  return loc;
}

}  // namespace abslam::sim::gl
