#include "slam/match/keypoint_grid.h"

#include <algorithm>
#include <cmath>

namespace abslam {

KeypointGrid::KeypointGrid(const std::vector<cv::KeyPoint>& keypoints, cv::Size image_size,
                           float cell)
    : keypoints_(keypoints), cell_(std::max(cell, 1.0f)) {
  cols_ = std::max(1, static_cast<int>(std::ceil(image_size.width / cell_)));
  rows_ = std::max(1, static_cast<int>(std::ceil(image_size.height / cell_)));
  // Counting sort into one flat array: two passes, no per-cell vectors.
  const size_t n_cells = static_cast<size_t>(cols_) * static_cast<size_t>(rows_);
  std::vector<int> cell_of(keypoints.size());
  start_.assign(n_cells + 1, 0);
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const int cx = std::clamp(static_cast<int>(keypoints[i].pt.x / cell_), 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(keypoints[i].pt.y / cell_), 0, rows_ - 1);
    cell_of[i] = cy * cols_ + cx;
    ++start_[cell_of[i] + 1];
  }
  for (size_t c = 0; c < n_cells; ++c) start_[c + 1] += start_[c];
  index_.resize(keypoints.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < keypoints.size(); ++i) index_[fill[cell_of[i]]++] = static_cast<int>(i);
}

int KeypointGrid::Nearest(const cv::Point2f& p, float radius) const {
  const int x0 = std::max(0, static_cast<int>((p.x - radius) / cell_));
  const int x1 = std::min(cols_ - 1, static_cast<int>((p.x + radius) / cell_));
  const int y0 = std::max(0, static_cast<int>((p.y - radius) / cell_));
  const int y1 = std::min(rows_ - 1, static_cast<int>((p.y + radius) / cell_));
  int best = -1;
  float best_d2 = radius * radius;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const int c = y * cols_ + x;
      for (int k = start_[c]; k < start_[c + 1]; ++k) {
        const int i = index_[k];
        const float dx = keypoints_[i].pt.x - p.x, dy = keypoints_[i].pt.y - p.y;
        const float d2 = dx * dx + dy * dy;
        if (d2 <= best_d2 && (best < 0 || d2 < best_d2 || i < best)) {
          best_d2 = d2;
          best = i;
        }
      }
    }
  }
  return best;
}

}  // namespace abslam
