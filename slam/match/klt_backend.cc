#include "slam/match/klt_backend.h"

#include <opencv2/video/tracking.hpp>

#include "slam/match/klt.h"

namespace abslam {

namespace {

class OpenCvKlt final : public KltBackend {
 public:
  explicit OpenCvKlt(const KltBackendOptions& o) : o_(o) {}
  void BuildPyramid(const cv::Mat& grey, std::vector<cv::Mat>* pyramid) const override {
    cv::buildOpticalFlowPyramid(grey, *pyramid, cv::Size(o_.window, o_.window), o_.pyramid_levels,
                                true);
  }
  void Track(const std::vector<cv::Mat>& from_pyramid, const std::vector<cv::Mat>& to_pyramid,
             const std::vector<cv::Point2f>& from, std::vector<cv::Point2f>* to,
             std::vector<uchar>* status, int max_iterations) const override {
    // No error output: OpenCV then skips the residual's extra pass over each window.
    cv::calcOpticalFlowPyrLK(from_pyramid, to_pyramid, from, *to, *status, cv::noArray(),
                             cv::Size(o_.window, o_.window), o_.pyramid_levels,
                             cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                              max_iterations, o_.epsilon),
                             cv::OPTFLOW_USE_INITIAL_FLOW);
  }

 private:
  KltBackendOptions o_;
};

class OwnKlt final : public KltBackend {
 public:
  explicit OwnKlt(const KltBackendOptions& o) : o_(o) {}
  void BuildPyramid(const cv::Mat& grey, std::vector<cv::Mat>* pyramid) const override {
    BuildKltPyramid(grey, o_.window, o_.pyramid_levels, pyramid);
  }
  void Track(const std::vector<cv::Mat>& from_pyramid, const std::vector<cv::Mat>& to_pyramid,
             const std::vector<cv::Point2f>& from, std::vector<cv::Point2f>* to,
             std::vector<uchar>* status, int max_iterations) const override {
    KltParams klt;
    klt.window = o_.window;
    klt.max_level = o_.pyramid_levels;
    klt.max_iterations = max_iterations;
    klt.epsilon = o_.epsilon;
    KltTrack(from_pyramid, to_pyramid, from, to, status, klt);
  }

 private:
  KltBackendOptions o_;
};

}  // namespace

std::unique_ptr<const KltBackend> MakeOpenCvKlt(const KltBackendOptions& options) {
  return std::make_unique<OpenCvKlt>(options);
}

std::unique_ptr<const KltBackend> MakeOwnKlt(const KltBackendOptions& options) {
  return std::make_unique<OwnKlt>(options);
}

}  // namespace abslam
