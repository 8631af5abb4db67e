#include "sim/generate/image_stage.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "sim/sensors/camera_model.h"

namespace abslam::sim {
namespace {

// The camera model as a stage: the renderer draws its (wider, noise-free) view, the model
// remaps, adds the photometric chain and meters for its auto-exposure.
class CameraModelStage : public ImageStage {
 public:
  explicit CameraModelStage(const Scenario& s)
      : model_(s.camera.model,
               PinholeCamera::FromHfov(s.camera.width, s.camera.height, s.camera.hfov_deg),
               s.camera.exposure_ms, s.seed, s.camera.colour ? 3 : 1) {
    const PinholeCamera& r = model_.render_camera();
    if (model_.lens().HasDistortion()) {
      spdlog::info("camera model: {} lens, render {}x{} at {:.3f} x the output's focal length",
                   LensTypeName(model_.lens().type), r.width, r.height,
                   r.fx / model_.lens().intrinsics.fx);
    }
  }
  cv::Mat Apply(const cv::Mat& image, const FrameInfo& frame) override {
    const auto t0 = std::chrono::steady_clock::now();
    cv::Mat out = model_.Process(image, frame.index);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  PinholeCamera RenderCamera(const PinholeCamera& output) const override {
    (void)output;
    return model_.render_camera();
  }
  cv::Mat ApplyDepth(const cv::Mat& depth) const override { return model_.RemapDepth(depth); }
  void FillMeta(SequenceMeta* meta) const override {
    meta->camera = model_.calib_camera();
    meta->lens = model_.lens().type;
    meta->lens_coeffs = model_.lens().coeffs;
    meta->exposures = model_.exposures();
    meta->pcalib_txt = model_.chain().PcalibText();
    meta->vignette_png = model_.chain().VignettePng();
  }
  double seconds() const override { return seconds_; }

 private:
  CameraModel model_;
  double seconds_ = 0.0;
};

}  // namespace

ImageStages ImageStagesFromScenario(const Scenario& scenario) {
  ImageStages stages;
  if (scenario.camera.model.enabled) stages.push_back(std::make_unique<CameraModelStage>(scenario));
  return stages;
}

cv::Mat ApplyImageStages(const ImageStages& stages, cv::Mat image, const FrameInfo& frame) {
  for (const auto& stage : stages) image = stage->Apply(image, frame);
  return image;
}

}  // namespace abslam::sim
