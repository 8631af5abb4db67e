#include "slam/match/klt.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

namespace abslam {

namespace klt_avx2 {
void TrackPoints(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to,
                 const std::vector<cv::Point2f>& from_uv, std::vector<cv::Point2f>* to_uv,
                 std::vector<uchar>* status, const KltParams& params);
}
namespace klt_base {
void TrackPoints(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to,
                 const std::vector<cv::Point2f>& from_uv, std::vector<cv::Point2f>* to_uv,
                 std::vector<uchar>* status, const KltParams& params);
}

int KltPyramidBorder(int window) { return window + kKltLanes + 1; }

void BuildKltPyramid(const cv::Mat& grey, int window, int max_level,
                     std::vector<cv::Mat>* pyramid) {
  CV_Assert(grey.type() == CV_8UC1 && window >= 3 && window <= KltParams::kMaxWindow);
  const int border = KltPyramidBorder(window);
  pyramid->resize(static_cast<size_t>(max_level) + 1);
  cv::Mat level = grey, halved;
  int n = 0;
  for (int l = 0; l <= max_level; ++l) {
    if (l > 0) {
      if ((level.cols + 1) / 2 <= window || (level.rows + 1) / 2 <= window) break;
      cv::pyrDown(level, halved);
      level = halved;
    }
    // The bordered buffer of this level, reused when its size is unchanged.
    cv::Mat full;
    cv::Mat& roi = (*pyramid)[l];
    if (!roi.empty() && roi.size() == level.size()) {
      full = roi;
      full.adjustROI(border, border, border, border);
    }
    cv::copyMakeBorder(level, full, border, border, border, border, cv::BORDER_REFLECT_101);
    roi = full(cv::Rect(border, border, level.cols, level.rows));
    level = roi;
    n = l + 1;
  }
  pyramid->resize(static_cast<size_t>(n));
}

bool KltUsesAvx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}

void KltTrack(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to,
              const std::vector<cv::Point2f>& from_uv, std::vector<cv::Point2f>* to_uv,
              std::vector<uchar>* status, const KltParams& params, KltKernel kernel) {
  const bool avx2 = kernel == KltKernel::kAvx2 || (kernel == KltKernel::kAuto && KltUsesAvx2());
  CV_Assert(kernel != KltKernel::kAvx2 || KltUsesAvx2());
  (avx2 ? klt_avx2::TrackPoints : klt_base::TrackPoints)(from, to, from_uv, to_uv, status, params);
}

}  // namespace abslam
