#include "sim/generate/image_stage.h"

namespace abslam::sim {

ImageStages ImageStagesFromScenario(const Scenario& scenario) {
  (void)scenario;  // no scenario key selects a post-render stage yet
  return {};
}

cv::Mat ApplyImageStages(const ImageStages& stages, cv::Mat image, const FrameInfo& frame) {
  for (const auto& stage : stages) image = stage->Apply(image, frame);
  return image;
}

}  // namespace abslam::sim
