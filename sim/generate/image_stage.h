// Post-render image stages: what happens to a frame between the renderer and the sink (lens
// distortion, a photometric chain, exposure control driven by the images). The frame loop
// (generate.cc) runs the stages of ImageStagesFromScenario on every image, in frame order, on
// the generating thread, after the image is back from the renderer and before the sink and the
// preview see it. A stage may keep state from frame to frame: it sees every frame exactly once,
// in index order, whether or not frames are pipelined.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/scenario/scenario.h"

namespace abslam::sim {

// What a stage knows of the frame it processes.
struct FrameInfo {
  int64_t index = 0;         // 0, 1, ... in timestamp order
  int64_t timestamp_ns = 0;  // the frame's timestamp (mid-exposure, middle row)
  double exposure_s = 0.0;   // shutter time the frame was rendered with
};

class ImageStage {
 public:
  virtual ~ImageStage() = default;
  // Returns the processed image (8-bit, the size of the input). The input is not modified.
  virtual cv::Mat Apply(const cv::Mat& image, const FrameInfo& frame) = 0;
};

using ImageStages = std::vector<std::unique_ptr<ImageStage>>;

// The stages a scenario asks for, in the order they run. Empty for a scenario without any: the
// rendered image is then written as it is.
ImageStages ImageStagesFromScenario(const Scenario& scenario);

// Runs the stages in order on image.
cv::Mat ApplyImageStages(const ImageStages& stages, cv::Mat image, const FrameInfo& frame);

}  // namespace abslam::sim
