// Rotation-consistency check of ORB-SLAM (docs/tracking.md): a histogram of
// the keypoint angle differences of matched pairs, 30 bins, keeping the three fullest
// (second and third only if they hold at least 0.1 of the fullest). Angles in degrees.
#pragma once

#include <vector>

namespace abslam {

// Returns keep[i] for each angle difference (angle1 - angle2, any range).
// `orbslam_quirk` reproduces ORB-SLAM's binning (bin = round(rot / 30)) when true; false uses
// 30 bins of 12 degrees over [0, 360) with wrap-around, which is what the check intends.
std::vector<bool> RotationConsistency(const std::vector<float>& angle_diff_deg,
                                      int histo_length = 30, bool orbslam_quirk = false);

}  // namespace abslam
