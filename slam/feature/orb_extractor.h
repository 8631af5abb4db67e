// ORB feature extraction in the ORB-SLAM3 manner (reference/orbslam3.md section 1):
// an image pyramid (scale 1.2, 8 levels), FAST per grid cell with a fallback threshold,
// a quadtree spread, intensity-centroid orientation and 256-bit steered rBRIEF.
// Keypoint coordinates are level-0 pixels of the input image (distorted, as measured).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace abslam {

struct OrbExtractorOptions {
  int n_features = 1000;      // total keypoints over all levels
  double scale_factor = 1.2;  // between pyramid levels
  int n_levels = 8;
  int ini_th_fast = 20;  // FAST threshold tried first in every cell
  int min_th_fast = 7;   // fallback threshold when a cell yields nothing
  void Check() const;    // throws InputError naming the field when out of range
};

// nFeatures for an image width, as ORB-SLAM3's shipped settings choose it: 1000 (EuRoC, TUM),
// 2000 for images 1200 px wide or more (KITTI).
inline int DefaultFeatureCount(int image_width) { return image_width >= 1200 ? 2000 : 1000; }

class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbExtractorOptions& options);

  // grey: CV_8UC1. keypoints: pt in level-0 pixels, octave = level, angle in degrees [0,360),
  // size = 31 * scale(level), response = FAST score. descriptors: N x 32 CV_8U, row i for
  // keypoint i. Keypoints are ordered by level.
  void Extract(const cv::Mat& grey, std::vector<cv::KeyPoint>* keypoints, cv::Mat* descriptors);

  const OrbExtractorOptions& options() const { return options_; }
  const std::vector<float>& ScaleFactors() const { return scale_factors_; }  // 1.2^level
  const std::vector<float>& LevelSigma2() const { return level_sigma2_; }    // scale^2
  const std::vector<float>& InvLevelSigma2() const { return inv_level_sigma2_; }
  const std::vector<int>& FeaturesPerLevel() const { return features_per_level_; }  // targets
  // Pyramid of the last extracted image (level 0 = the input). Level l is cv::resize'd from
  // level l-1 to round(size / 1.2^l).
  const std::vector<cv::Mat>& Pyramid() const { return pyramid_; }
  // Exact pixel-centre mapping between level-0 and level-l pixels of the last pyramid, as
  // cv::resize samples: x0 = (x_l + 0.5) * W0 / W_l - 0.5 (same for y with heights). Keypoints
  // are mapped this way (ORB-SLAM multiplies by 1.2^l, up to ~1.3 px off at the top level).
  cv::Point2f LevelToInput(const cv::Point2f& p_in_level, int level) const;
  cv::Point2f InputToLevel(const cv::Point2f& p_in_input, int level) const;

 private:
  void BuildPyramid(const cv::Mat& grey);

  OrbExtractorOptions options_;
  std::vector<float> scale_factors_, level_sigma2_, inv_level_sigma2_;
  std::vector<int> features_per_level_;
  std::vector<cv::Mat> pyramid_;  // new buffers every frame; level 0 shares the input's data
  cv::Mat blurred_padded_;        // scratch: one blurred level with a border for the pattern
};

// Hamming distance between two 32-byte descriptors.
int DescriptorDistance(const uint8_t* a, const uint8_t* b);
inline int DescriptorDistance(const cv::Mat& a, const cv::Mat& b) {
  return DescriptorDistance(a.ptr<uint8_t>(), b.ptr<uint8_t>());
}

}  // namespace abslam
