#include "slam/feature/brief_pattern.h"

#include <cmath>
#include <random>
#include <set>
#include <tuple>

namespace abslam {

namespace {

// Uniform in (0, 1) from the 32-bit Mersenne Twister, whose output sequence the standard fixes.
double Uniform01(std::mt19937* rng) { return ((*rng)() + 0.5) / 4294967296.0; }

// One standard normal sample by Box-Muller (the second value is dropped for simplicity).
double Normal(std::mt19937* rng) {
  const double u1 = Uniform01(rng);
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// A point from N(0, (S/5)^2) with S = 31 (the patch size), kept when within the radius.
void SamplePoint(std::mt19937* rng, int* x, int* y) {
  constexpr double kSigma = 31.0 / 5.0;
  constexpr int kR2 = kBriefPatternRadius * kBriefPatternRadius;
  for (;;) {
    const int px = static_cast<int>(std::lround(kSigma * Normal(rng)));
    const int py = static_cast<int>(std::lround(kSigma * Normal(rng)));
    if (px * px + py * py <= kR2) {
      *x = px;
      *y = py;
      return;
    }
  }
}

std::array<BriefPair, kBriefBits> MakePattern() {
  std::mt19937 rng(20260512u);
  std::array<BriefPair, kBriefBits> pattern{};
  std::set<std::tuple<int, int, int, int>> used;
  int n = 0;
  while (n < kBriefBits) {
    int x0, y0, x1, y1;
    SamplePoint(&rng, &x0, &y0);
    SamplePoint(&rng, &x1, &y1);
    if (x0 == x1 && y0 == y1) continue;
    // A pair and its reverse carry the same information.
    if (used.count({x0, y0, x1, y1}) || used.count({x1, y1, x0, y0})) continue;
    used.insert({x0, y0, x1, y1});
    pattern[n++] = {static_cast<int8_t>(x0), static_cast<int8_t>(y0), static_cast<int8_t>(x1),
                    static_cast<int8_t>(y1)};
  }
  return pattern;
}

}  // namespace

const std::array<BriefPair, kBriefBits>& BriefPattern() {
  static const std::array<BriefPair, kBriefBits> pattern = MakePattern();
  return pattern;
}

}  // namespace abslam
