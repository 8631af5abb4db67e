#include "sim/generate/image_source.h"

namespace abslam::sim {

ImageSource::ImageSource(const Scenario& s, const PinholeCamera& camera,
                         const std::shared_future<RoadGeometry>& road,
                         const ImageSourceOptions& options)
    : camera_(camera) {
  if (options.placeholder) return;
  RendererOptions o;
  o.camera = camera;
  o.scenes_root = options.scenes_root;
  o.scene = s.scene;
  o.time_of_day = s.time_of_day;
  o.weather = s.weather;
  o.shadows = s.shadows;
  o.noise_sigma = s.camera.noise_sigma;
  if (s.camera.model.enabled) {  // the camera model adds its own (sim/sensors/camera_model.h)
    o.noise_sigma = 0.0;
    o.shot_noise = false;
    o.vignetting = false;
  }
  o.seed = s.seed;
  o.grey = !s.camera.colour;
  o.fps = s.camera.fps;
  o.blur = options.blur;
  o.max_subframe_step_px = options.max_subframe_step_px;
  o.pipelined = options.pipelined;
  o.render_processes = options.render_processes;
  renderer_ = std::make_unique<SceneRenderer>(o, [road] { return road.get(); });
}

StageTimes ImageSource::Stages() const {
  if (!renderer_) return {};
  const RenderTimings& t = renderer_->timings();
  return {t.scene_s, t.blur_s, t.sensor_s, t.subframes, t.triangles};
}

int ImageSource::RenderProcesses() const { return renderer_ ? renderer_->render_processes() : 0; }

double ImageSource::RenderProcessesCpuSeconds() const {
  return renderer_ ? renderer_->render_processes_cpu_seconds() : 0.0;
}

cv::Mat ImageSource::Exposure(const std::vector<Rigid3d>& poses, int64_t index) {
  if (renderer_) return renderer_->RenderExposure(poses, index);
  cv::Mat img(camera_.height, camera_.width, CV_8UC1, cv::Scalar(128));
  img.at<uint8_t>(0, 0) = uint8_t(index & 0xFF);
  return img;
}

void ImageSource::Submit(const std::vector<Rigid3d>& poses, int64_t index) {
  if (renderer_) {
    renderer_->SubmitExposure(poses, index);
    return;
  }
  placeholders_.push_back(Exposure(poses, index));
}

cv::Mat ImageSource::Retrieve() {
  if (renderer_) return renderer_->RetrieveExposure();
  cv::Mat img = placeholders_.front();
  placeholders_.pop_front();
  return img;
}

int ImageSource::max_in_flight() const { return renderer_ ? SceneRenderer::kMaxInFlight : 1; }

cv::Mat ImageSource::Depth(const Rigid3d& pose) {
  if (renderer_) return renderer_->RenderDepth(pose);
  return cv::Mat(camera_.height, camera_.width, CV_32F, cv::Scalar(0.f));
}

}  // namespace abslam::sim
