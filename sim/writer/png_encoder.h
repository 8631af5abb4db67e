// Fast lossless PNG encoder for the sequence writer: one fixed row filter and Huffman-only
// deflate (dynamic codes per block, no LZ77 matching: sensor noise defeats matching anyway).
// Output bytes depend only on the pixels, so sequences stay byte-deterministic.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace abslam::sim {

enum class PngFilter : uint8_t { kNone = 0, kSub = 1, kUp = 2, kAverage = 3, kPaeth = 4 };

struct PngOptions {
  PngFilter filter = PngFilter::kPaeth;
  int rows_per_block = 48;  // one deflate block (own Huffman code) per this many rows
  void Check() const;
};

// Encodes CV_8UC1 (grey), CV_8UC3 (BGR, written as RGB) or CV_16UC1 (grey, 16 bit) to a
// complete PNG file in memory. Throws std::invalid_argument for other types.
std::vector<uint8_t> EncodePng(const cv::Mat& image, const PngOptions& options = {});

}  // namespace abslam::sim
