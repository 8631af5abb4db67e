// ORB extraction of the next input frame on a second thread while the current one is tracked:
// the threaded runner's pipelining. The work is the extractor's own, so the keypoints and
// descriptors are the same bytes as an extraction in place.
#pragma once

#include <cstdint>
#include <future>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "slam/feature/orb_extractor.h"

namespace abslam {

class ExtractionAhead {
 public:
  struct Result {
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    double wall_ms = 0.0;  // the extraction's wall time on its thread
    double cpu_ms = 0.0;   // and that thread's CPU time
  };

  ExtractionAhead() = default;
  ~ExtractionAhead() { Drop(); }
  ExtractionAhead(const ExtractionAhead&) = delete;
  ExtractionAhead& operator=(const ExtractionAhead&) = delete;

  // Starts extracting `grey` (CV_8UC1, kept by reference count) with `extractor` on a thread of
  // its own; `timestamp_ns` names the frame. The extractor must not be used elsewhere until
  // Take or Drop returns. A started extraction not yet taken is dropped first.
  void Start(OrbExtractor* extractor, const cv::Mat& grey, int64_t timestamp_ns);
  // The started extraction's result when it is of this frame with this extractor (waits for
  // it); otherwise nothing, and the started work is dropped. Either way none is pending after.
  std::optional<Result> Take(const OrbExtractor* extractor, int64_t timestamp_ns);
  // Waits for a started extraction and forgets it.
  void Drop();
  bool Pending() const { return pending_.valid(); }

 private:
  std::future<Result> pending_;
  const OrbExtractor* extractor_ = nullptr;
  int64_t timestamp_ns_ = 0;
};

}  // namespace abslam
