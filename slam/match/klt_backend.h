// The KLT implementation behind FlowMatcher, chosen once when the matcher is made
// (Flow.opencvKlt): OpenCV's calcOpticalFlowPyrLK on its pyramids with derivative images, or the
// own kernel of klt.h on its bordered pyramids. Each builds the pyramids its own pass reads, so a
// pyramid is only ever passed back to the backend that built it.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace abslam {

struct KltBackendOptions {
  int window = 21;         // odd window side in pixels
  int pyramid_levels = 3;  // levels above the base
  double epsilon = 0.01;   // stop when a step is shorter (pixels of the level)
};

class KltBackend {
 public:
  virtual ~KltBackend() = default;
  // The pyramid of one (filtered) grey frame, reusing `pyramid`'s buffers where it can.
  virtual void BuildPyramid(const cv::Mat& grey, std::vector<cv::Mat>* pyramid) const = 0;
  // Tracks `from` (pixels of `from_pyramid`'s base) into `to_pyramid`: `to` holds the initial
  // guesses on entry and the tracked positions on return; status[i] = 0 where a track failed.
  virtual void Track(const std::vector<cv::Mat>& from_pyramid,
                     const std::vector<cv::Mat>& to_pyramid, const std::vector<cv::Point2f>& from,
                     std::vector<cv::Point2f>* to, std::vector<uchar>* status,
                     int max_iterations) const = 0;
};

std::unique_ptr<const KltBackend> MakeOpenCvKlt(const KltBackendOptions& options);
std::unique_ptr<const KltBackend> MakeOwnKlt(const KltBackendOptions& options);

}  // namespace abslam
