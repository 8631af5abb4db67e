// Hamming distance of 256-bit ORB descriptors (32 bytes), for the map and matching stages.
#pragma once

#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>

#include "slam/util/popcount.h"

namespace abslam {

inline int HammingDistance256(const uint8_t* a, const uint8_t* b) {
  int d = 0;
  for (int i = 0; i < 4; ++i) {
    uint64_t x, y;
    std::memcpy(&x, a + 8 * i, 8);
    std::memcpy(&y, b + 8 * i, 8);
    d += Popcount64(x ^ y);
  }
  return d;
}

// The two smallest distances offered and the index of the smallest (nearest-neighbour ratio
// tests).
struct BestTwoDistances {
  int best = 257, second = 257, index = -1;
  void Offer(int distance, int i) {
    if (distance < best) {
      second = best;
      best = distance;
      index = i;
    } else if (distance < second) {
      second = distance;
    }
  }
  // A match within max_distance that beats the second best by the ratio.
  bool Passes(int max_distance, double ratio) const {
    return index >= 0 && best <= max_distance && best < ratio * second;
  }
};

inline int HammingDistance256(const cv::Mat& a, const cv::Mat& b) {
  return HammingDistance256(a.ptr<uint8_t>(), b.ptr<uint8_t>());
}

// The two nearest of `n` descriptors stored row after row (32 bytes each) from `rows` to
// `query`, offered in row order (index: the row). A brute-force scan with a popcnt clone.
BestTwoDistances NearestTwo(const uint8_t* query, const uint8_t* rows, int n);

}  // namespace abslam
