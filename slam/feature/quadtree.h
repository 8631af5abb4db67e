// Spatial spread of keypoints in the ORB-SLAM manner: split a region into a quadtree until it
// has about `n_target` non-empty leaves, then keep the strongest keypoint of every leaf.
// Coordinates are those of the keypoints (pixels of one pyramid level).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace abslam {

// Region [min_x, max_x] x [min_y, max_y] must contain every keypoint. The root is cut into
// round(width / height) nodes side by side. The result may exceed n_target by up to 3 (the
// last split) and is smaller when there are fewer keypoints. Deterministic for a given input.
std::vector<cv::KeyPoint> DistributeQuadtree(const std::vector<cv::KeyPoint>& keypoints,
                                             float min_x, float max_x, float min_y, float max_y,
                                             int n_target);

}  // namespace abslam
