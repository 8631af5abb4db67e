// Off-screen OpenGL 3.3+ core context on OSMesa (llvmpipe). One context per renderer; it is
// made current on the calling thread at construction and by MakeCurrent(). Sizes in pixels.
#pragma once

#include <string>
#include <vector>

namespace abslam::sim {

class OffscreenContext {
 public:
  // Throws std::runtime_error when OSMesa cannot create a core context of at least GL 3.3.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void MakeCurrent();
  const std::string& renderer_name() const { return renderer_name_; }
  const std::string& version() const { return version_; }
  // Whether this process has ever asked OSMesa for a context, or said it will
  // (MarkWillCreate: a thread about to make one); render_process.h forks only before.
  static bool EverCreated();
  static void MarkWillCreate();

 private:
  void* ctx_ = nullptr;  // OSMesaContext
  int width_, height_;
  std::vector<unsigned char> buffer_;  // default framebuffer (unused: we draw into FBOs)
  std::string renderer_name_, version_;
};

}  // namespace abslam::sim
