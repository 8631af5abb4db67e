// Pyramidal Lucas-Kanade point tracking (forward additive, Bouguet's scheme as in OpenCV's
// calcOpticalFlowPyrLK), written for the flow path's sizes: float arithmetic on a window whose
// rows are padded to a multiple of 8, AVX2 where the CPU has it. The template's gradients are
// the Scharr derivatives of the template patch itself (bilinear interpolation and the Scharr
// filter commute), so a pyramid needs no derivative images. Both code paths do the same float
// operations in the same order, so the result does not depend on which one runs.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace abslam {

// The kernel's vector width in floats: window rows are padded to a multiple of it.
inline constexpr int kKltLanes = 8;

struct KltParams {
  int window = 21;                       // odd window side in pixels, at most kMaxWindow
  int max_level = 3;                     // levels above the base that are used
  int max_iterations = 30;               // per level
  double epsilon = 0.01;                 // stop when a step is shorter (pixels of the level)
  double min_eigen = 1e-4;               // OpenCV's minEigThreshold, in its units (see klt.cc)
  static constexpr int kMaxWindow = 61;  // Flow.window's limit
};

// A pyramid for KltTrack: level l is level l-1 halved (cv::pyrDown), each with a replicated
// border (BORDER_REFLECT_101) of KltPyramidBorder(window) pixels that the windows may read.
int KltPyramidBorder(int window);
void BuildKltPyramid(const cv::Mat& grey, int window, int max_level, std::vector<cv::Mat>* pyramid);

// Tracks `from_uv` (pixels of `from`'s level 0) into `to`. `to_uv` holds the initial guesses on
// entry and the tracked positions on return; status[i] = 0 where a point left the image's
// reach or its window has too little texture at level 0. Levels above the pyramids' depth are
// not used.
// kernel: the code path (kAuto: AVX2 where the CPU has it); all give the same bytes.
enum class KltKernel { kAuto, kAvx2, kBase };
bool KltUsesAvx2();  // the CPU has AVX2
void KltTrack(const std::vector<cv::Mat>& from, const std::vector<cv::Mat>& to,
              const std::vector<cv::Point2f>& from_uv, std::vector<cv::Point2f>* to_uv,
              std::vector<uchar>* status, const KltParams& params,
              KltKernel kernel = KltKernel::kAuto);

}  // namespace abslam
