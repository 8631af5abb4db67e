#include "sim/render/gl_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <stdexcept>

namespace abslam::sim {
namespace {
std::atomic<bool> g_ever_created{false};
}  // namespace

bool OffscreenContext::EverCreated() { return g_ever_created.load(); }
void OffscreenContext::MarkWillCreate() { g_ever_created.store(true); }

OffscreenContext::OffscreenContext(int width, int height) : width_(width), height_(height) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  g_ever_created.store(true);
  ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx_ == nullptr) throw std::runtime_error("OSMesa: cannot create a GL 3.3 core context");
  buffer_.resize(static_cast<size_t>(width_) * height_ * 4);
  MakeCurrent();
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (renderer == nullptr || version == nullptr) {
    throw std::runtime_error("OSMesa: glGetString returned NULL (is libGL linked before OSMesa?)");
  }
  renderer_name_ = renderer;
  version_ = version;
  spdlog::debug("render: OSMesa context {} / {}", renderer_name_, version_);
}

OffscreenContext::~OffscreenContext() {
  if (ctx_ != nullptr) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void OffscreenContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width_,
                         height_)) {
    throw std::runtime_error("OSMesa: make current failed");
  }
}

}  // namespace abslam::sim
