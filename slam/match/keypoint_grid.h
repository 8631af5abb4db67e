// Nearest-keypoint look-up on a uniform grid of square cells: the flow path's snapping of
// tracked points to the current frame's ORB keypoints (docs/tracking.md, flow path).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace abslam {

class KeypointGrid {
 public:
  // Keeps a reference to `keypoints`: they must outlive the grid. `cell` in pixels (>= 1).
  KeypointGrid(const std::vector<cv::KeyPoint>& keypoints, cv::Size image_size, float cell);
  // Index of the keypoint nearest to `p` within `radius` pixels, -1 if none. Ties go to the
  // lower index, so the answer does not depend on the cell order.
  int Nearest(const cv::Point2f& p, float radius) const;

 private:
  const std::vector<cv::KeyPoint>& keypoints_;
  float cell_;
  int cols_ = 1, rows_ = 1;
  // Keypoint indices sorted by cell; cell c holds indices [start_[c], start_[c + 1]).
  std::vector<int> start_, index_;
};

}  // namespace abslam
