// Small OpenGL helpers of the renderer: shader programs, cached uniform locations, colour
// targets (FBO + texture + depth) and box-in-frustum tests. Internal to sim/render.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Core>
#include <map>
#include <string>

namespace abslam::sim::gl {

// Compiles and links; the fragment body gets the version, defines, shared types and sensor
// functions prepended (gl_shaders.h). Throws std::runtime_error with the GLSL log on failure.
GLuint Link(const std::string& defines, const char* vs, const char* fs);

// Uniform locations looked up once per program.
class Uniforms {
 public:
  Uniforms() = default;
  explicit Uniforms(GLuint program) : program_(program) {}
  GLint operator[](const char* name);

 private:
  GLuint program_ = 0;
  std::map<std::string, GLint> cache_;
};

inline void SetVec3(GLint loc, const Eigen::Vector3f& v) { glUniform3f(loc, v.x(), v.y(), v.z()); }

// True when the box is (at least partly) inside the view frustum and within max_dist_m.
bool BoxVisible(const Eigen::Matrix4f& clip_from_world, const Eigen::Vector3f& lo,
                const Eigen::Vector3f& hi, const Eigen::Vector3f& cam_pos, float max_dist_m);

struct ColorTarget {
  GLuint fbo = 0, tex = 0, depth_rb = 0, depth_tex = 0;
};

// Colour texture + optional depth (renderbuffer, or a sampleable texture with depth_texture).
ColorTarget MakeTarget(int w, int h, GLenum internal_format, GLenum format, GLenum type,
                       bool with_depth, bool depth_texture = false);

}  // namespace abslam::sim::gl
