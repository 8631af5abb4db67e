// Geometric check of a place candidate (only the query descriptors in query_mask, if given) between
// two views of their own (frames or keyframes without map points in common): brute-force descriptor
// matching with a ratio test, then a fundamental-matrix RANSAC, as iBoW-LCD confirms its islands.
// The index ranks places by shared appearance; rendered and real towns repeat textures, so a
// ranking alone cannot tell a revisit from a look-alike, and this check (or the loop closer's
// Sim(3)) decides.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace abslam::place {

struct PlaceVerifierOptions {
  int max_distance = 50;   // Hamming bits
  double ratio = 0.8;      // best / second best
  double ransac_px = 2.0;  // epipolar distance threshold
  double confidence = 0.99;
  int min_inliers = 40;
  void Check() const;
};

struct PlaceVerification {
  int matches = 0;  // after the ratio test
  int inliers = 0;  // of the fundamental matrix
  bool accepted = false;
};

PlaceVerification VerifyPlace(const std::vector<cv::KeyPoint>& query_keypoints,
                              const cv::Mat& query_descriptors,
                              const std::vector<cv::KeyPoint>& place_keypoints,
                              const cv::Mat& place_descriptors,
                              const PlaceVerifierOptions& options = {},
                              const std::vector<bool>* query_mask = nullptr);

}  // namespace abslam::place
