// Hamming distance of 256-bit ORB descriptors (32 bytes), for the map and matching stages.
#pragma once

#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>

namespace abslam {

inline int HammingDistance256(const uint8_t* a, const uint8_t* b) {
  int d = 0;
  for (int i = 0; i < 4; ++i) {
    uint64_t x, y;
    std::memcpy(&x, a + 8 * i, 8);
    std::memcpy(&y, b + 8 * i, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

inline int HammingDistance256(const cv::Mat& a, const cv::Mat& b) {
  return HammingDistance256(a.ptr<uint8_t>(), b.ptr<uint8_t>());
}

}  // namespace abslam
