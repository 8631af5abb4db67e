// Shared pieces of the mapping tests: a 640x480 pinhole camera (90 deg hfov), random ORB-like
// descriptors and bit flips of them, and keyframes built from pixel positions (level 0).
#pragma once

#include <random>
#include <vector>

#include "slam/map/map.h"

namespace abslam::mapping_test {

inline const PinholeCamera kCam = PinholeCamera::FromHfov(640, 480, 90);

inline cv::Mat RandomDescriptor(std::mt19937* rng) {
  cv::Mat d(1, 32, CV_8U);
  for (int b = 0; b < 32; ++b) d.at<uint8_t>(b) = static_cast<uint8_t>((*rng)());
  return d;
}

// The descriptor with its first `bits` bits flipped.
inline cv::Mat Flip(const cv::Mat& d, int bits) {
  cv::Mat out = d.clone();
  for (int k = 0; k < bits; ++k) out.at<uint8_t>(k / 8) ^= static_cast<uint8_t>(1 << (k % 8));
  return out;
}

inline KeyFrame* MakeKeyFrame(Map* map, EntityId id, const Rigid3d& cam_from_world,
                              const std::vector<Eigen::Vector2d>& uv, const cv::Mat& descriptors) {
  std::vector<cv::KeyPoint> kps;
  for (const auto& p : uv) {
    kps.emplace_back(cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y())), 31.f, 0.f,
                     1.f, 0);
  }
  Frame f(id, 0, kps, descriptors, kCam, ScalePyramid::Make(8, 1.2), ImageBounds::Of(kCam));
  f.cam_from_world = cam_from_world;
  return map->CreateKeyFrame(f);
}

}  // namespace abslam::mapping_test
