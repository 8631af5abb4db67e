// Where generated frames go: the interface the frame loop (sim/generate/generate.h) writes
// through, and everything a finished sequence records besides its images. SequenceWriter is
// the sink that writes a sequence folder; tests and decorators (a preview collector) are others.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/sensors/sensors.h"
#include "slam/geometry/camera.h"
#include "slam/geometry/rigid3.h"

namespace abslam::sim {

struct SequenceMeta {
  PinholeCamera camera;
  int fps = 30;
  bool rgb_images = false;           // false: 8-bit grey PNGs (Camera.RGB is 0 either way: BGR)
  Rigid3d body_from_cam;             // nominal mount, T_BS of cam0
  std::vector<CameraSample> frames;  // ground truth per written image, same order
  std::vector<ImuSample> imu;
  std::vector<BodyGroundTruth> body_gt;
  int imu_rate_hz = 200;
  ImuNoiseOptions imu_noise;
  std::string scenario_yaml;  // resolved scenario
  std::string scenario_name;
  uint64_t seed = 0;
  std::string generator = "abslam generate 0.1.0";
  int physics_hz = 600;
  double path_length_m = 0.0;
  double simulated_s = 0.0;
  bool has_depth = false;
};

// Receives a sequence frame by frame, in timestamp order, then either Finish or Abort once.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // An 8-bit image (grey or BGR) taken at timestamp_ns (ns from the start of recording).
  virtual void AddImage(int64_t timestamp_ns, const cv::Mat& image) = 0;
  // Metric depth (CV_32F, metres along the optical axis) of the frame at timestamp_ns.
  virtual void AddDepth(int64_t timestamp_ns, const cv::Mat& depth_m) = 0;
  // The sequence is complete: meta.frames holds one sample per image added, in order.
  virtual void Finish(const SequenceMeta& meta) = 0;
  // The sequence is abandoned: nothing of it may remain. Safe to call more than once.
  virtual void Abort() noexcept = 0;
};

}  // namespace abslam::sim
