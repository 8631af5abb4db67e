// The 256 point pairs of the steered BRIEF test, in patch pixels relative to the keypoint
// (x right, y down). Generated deterministically (seeded isotropic Gaussian, BRIEF "G II").
#pragma once

#include <array>
#include <cstdint>

namespace abslam {

struct BriefPair {
  int8_t x0, y0, x1, y1;
};

constexpr int kBriefBits = 256;
// Every point lies within this radius, so any rotation of it stays inside the 31x31 patch.
constexpr int kBriefPatternRadius = 13;

// The same table in every run and on every platform (own generator, no std distributions).
const std::array<BriefPair, kBriefBits>& BriefPattern();

}  // namespace abslam
