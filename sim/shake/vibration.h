// Seeded, band-limited camera vibration for `abslam shake`: pitch-dominant rotation of the
// camera about its optical centre, a sum of sinusoids with frequencies in [1.3, 6.9] Hz.
// Angles in radians about the camera optical axes (x right = pitch, y down = yaw, z = roll).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace abslam {

struct VibrationOptions {
  double amplitude_deg = 1.0;  // peak |pitch| over the sequence, degrees
  uint64_t seed = 0;           // same seed, same vibration
  double min_freq_hz = 1.3;    // band of the sinusoid mix
  double max_freq_hz = 6.9;
  int components = 5;       // sinusoids per axis
  double yaw_ratio = 0.35;  // peak |yaw| / peak |pitch|
  double roll_ratio = 0.2;  // peak |roll| / peak |pitch|
  void Check() const;       // throws InputError
};

class Vibration {
 public:
  // Peaks are normalised over [t_begin_s, t_end_s] sampled every millisecond.
  Vibration(const VibrationOptions& options, double t_begin_s, double t_end_s);

  // (pitch, yaw, roll) at time t, radians.
  Eigen::Vector3d AnglesRad(double t_s) const;
  // Orientation of the shaken camera in the original camera frame: p_cam = cam_from_shaken
  // p_shaken.
  Eigen::Matrix3d CamFromShaken(double t_s) const;

  struct Component {
    double freq_hz, phase_rad, weight;
  };
  const std::vector<Component>& components(int axis) const { return axes_[axis]; }

 private:
  double Raw(int axis, double t_s) const;
  std::vector<Component> axes_[3];
  double scale_[3] = {0, 0, 0};
};

}  // namespace abslam
