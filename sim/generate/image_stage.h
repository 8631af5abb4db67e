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
#include "sim/writer/frame_sink.h"
#include "slam/geometry/camera.h"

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
  // Returns the processed image (8-bit, the output camera's size). The input is not modified.
  virtual cv::Mat Apply(const cv::Mat& image, const FrameInfo& frame) = 0;
  // The camera the renderer draws for this stage (a lens remap needs a wider view); the output
  // camera by default.
  virtual PinholeCamera RenderCamera(const PinholeCamera& output) const { return output; }
  // Depth rendered with RenderCamera -> depth in the output's pixels; unchanged by default.
  virtual cv::Mat ApplyDepth(const cv::Mat& depth) const { return depth; }
  // What the stage records in the sequence (calibration, exposures); nothing by default.
  virtual void FillMeta(SequenceMeta* meta) const { (void)meta; }
  // Seconds the stage has spent so far, for the cost summary.
  virtual double seconds() const { return 0.0; }
};

using ImageStages = std::vector<std::unique_ptr<ImageStage>>;

// The stages a scenario asks for, in the order they run. Empty for a scenario without any: the
// rendered image is then written as it is. The camera model (sim/sensors/camera_model.h) is one
// stage, when the scenario has one (camera.preset or a model key). Throws InputError naming the
// key for a lens that folds over inside the image.
ImageStages ImageStagesFromScenario(const Scenario& scenario);

// Runs the stages in order on image.
cv::Mat ApplyImageStages(const ImageStages& stages, cv::Mat image, const FrameInfo& frame);

}  // namespace abslam::sim
