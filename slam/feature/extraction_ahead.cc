#include "slam/feature/extraction_ahead.h"

#include <chrono>

#include "slam/util/thread_cpu.h"

namespace abslam {

void ExtractionAhead::Start(OrbExtractor* extractor, const cv::Mat& grey, int64_t timestamp_ns) {
  Drop();
  CV_Assert(extractor && grey.type() == CV_8UC1);
  extractor_ = extractor;
  timestamp_ns_ = timestamp_ns;
  pending_ = std::async(std::launch::async, [extractor, grey] {
    Result r;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = ThreadCpuMs();
    extractor->Extract(grey, &r.keypoints, &r.descriptors);
    r.cpu_ms = ThreadCpuMs() - c0;
    r.wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
  });
}

std::optional<ExtractionAhead::Result> ExtractionAhead::Take(const OrbExtractor* extractor,
                                                             int64_t timestamp_ns) {
  if (!pending_.valid()) return std::nullopt;
  Result r = pending_.get();
  if (extractor != extractor_ || timestamp_ns != timestamp_ns_) return std::nullopt;
  return r;
}

void ExtractionAhead::Drop() {
  if (pending_.valid()) pending_.get();
}

}  // namespace abslam
