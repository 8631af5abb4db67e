// Camera mount vibration: a damped rotational spring per axis (roll x, pitch y, yaw z of the
// mount frame, radians) excited by the chassis motion and by seeded white noise, which the
// resonator turns into band-limited noise around freq_hz. Zero amplitude = rigid mount.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace abslam::sim {

struct MountVibrationOptions {
  double amplitude_rad = 0.0;  // pitch amplitude of the noise part (RMS * sqrt 2), times scale
  double freq_hz = 12.0;
  double damping_ratio = 0.1;
  double lever_m = 0.3;  // cantilever length coupling chassis acceleration into rotation
  uint64_t seed = 0;
  void Check() const;
};

class MountVibration {
 public:
  explicit MountVibration(const MountVibrationOptions& options);
  // Advances by h seconds given the chassis angular acceleration and linear acceleration
  // (gravity removed), both in the body frame (x forward, y left, z up).
  void Step(double h, const Eigen::Vector3d& alpha_body, const Eigen::Vector3d& accel_body);
  // Current angles (roll, pitch, yaw) in radians.
  const Eigen::Vector3d& angles() const { return angle_; }
  bool enabled() const { return options_.amplitude_rad > 0.0; }

 private:
  MountVibrationOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d angle_ = Eigen::Vector3d::Zero(), rate_ = Eigen::Vector3d::Zero();
};

}  // namespace abslam::sim
