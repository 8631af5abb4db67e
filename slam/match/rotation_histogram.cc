#include "slam/match/rotation_histogram.h"

#include <cmath>

namespace abslam {

namespace {

int BinOf(float rot_deg, int histo_length, bool orbslam_quirk) {
  float rot = std::fmod(rot_deg, 360.0f);
  if (rot < 0.0f) rot += 360.0f;
  if (orbslam_quirk) {
    // ORB-SLAM multiplies by 1/HISTO_LENGTH instead of HISTO_LENGTH/360: 30-degree bins,
    // only bins 0..12 used, and 345..360 not wrapped onto 0 (docs/tracking.md).
    int bin = static_cast<int>(std::lround(rot * (1.0f / histo_length)));
    if (bin == histo_length) bin = 0;
    return bin;
  }
  const float width = 360.0f / histo_length;
  // Centre bin 0 on zero rotation so that small positive and negative differences share it.
  int bin = static_cast<int>(std::floor((rot + 0.5f * width) / width));
  if (bin >= histo_length) bin -= histo_length;
  return bin;
}

}  // namespace

std::vector<bool> RotationConsistency(const std::vector<float>& angle_diff_deg, int histo_length,
                                      bool orbslam_quirk) {
  std::vector<int> bins(angle_diff_deg.size());
  std::vector<int> counts(histo_length, 0);
  for (size_t i = 0; i < angle_diff_deg.size(); ++i) {
    bins[i] = BinOf(angle_diff_deg[i], histo_length, orbslam_quirk);
    ++counts[bins[i]];
  }
  // Three fullest bins; ties go to the lower bin index so the result is deterministic.
  int best[3] = {-1, -1, -1};
  for (int b = 0; b < histo_length; ++b) {
    if (counts[b] == 0) continue;
    for (int k = 0; k < 3; ++k) {
      if (best[k] < 0 || counts[b] > counts[best[k]]) {
        for (int j = 2; j > k; --j) best[j] = best[j - 1];
        best[k] = b;
        break;
      }
    }
  }
  std::vector<bool> keep_bin(histo_length, false);
  if (best[0] >= 0) {
    keep_bin[best[0]] = true;
    const int max_count = counts[best[0]];
    for (int k = 1; k < 3; ++k) {
      if (best[k] >= 0 && counts[best[k]] >= 0.1 * max_count) keep_bin[best[k]] = true;
    }
  }
  std::vector<bool> keep(angle_diff_deg.size());
  for (size_t i = 0; i < bins.size(); ++i) keep[i] = keep_bin[bins[i]];
  return keep;
}

}  // namespace abslam
