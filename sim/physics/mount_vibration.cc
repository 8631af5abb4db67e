// White noise q through theta'' + 2 zeta w theta' + w^2 theta = u has stationary variance
// q / (4 zeta w^3); q is chosen so that the pitch RMS equals amplitude / sqrt 2.
#include "sim/physics/mount_vibration.h"

#include <cmath>

#include "slam/util/error.h"

namespace abslam::sim {

void MountVibrationOptions::Check() const {
  Require(amplitude_rad >= 0.0, "shake.mount_vibration.amplitude_deg: expected >= 0");
  Require(freq_hz > 0.0, "shake.mount_vibration.freq_hz: expected > 0");
  Require(damping_ratio > 0.0 && damping_ratio < 2.0, "mount damping ratio: expected (0, 2)");
}

MountVibration::MountVibration(const MountVibrationOptions& options)
    : options_(options), rng_(options.seed * 0xD1B54A32D192ED03ull + 0x4D4F554E54ull) {
  options_.Check();
}

void MountVibration::Step(double h, const Eigen::Vector3d& alpha_body,
                          const Eigen::Vector3d& accel_body) {
  if (!enabled()) return;
  const double w = 2.0 * 3.14159265358979323846 * options_.freq_hz;
  const double z = options_.damping_ratio;
  const double rms = options_.amplitude_rad / std::sqrt(2.0);
  const double q = rms * rms * 4.0 * z * w * w * w;
  const double sigma = std::sqrt(q / h);
  // Relative noise per axis: roll, pitch, yaw.
  const Eigen::Vector3d axis_gain(0.6, 1.0, 0.3);
  // Base excitation: a camera on a flexible arm lags the chassis rotation, and vertical /
  // lateral acceleration bends the arm (pitch from vertical, roll from lateral).
  const Eigen::Vector3d motion(-alpha_body.x() + accel_body.y() / options_.lever_m,
                               -alpha_body.y() - accel_body.z() / options_.lever_m,
                               -alpha_body.z());
  // Half-step exact-ish integration: semi-implicit Euler (stable for w h < 2).
  for (int a = 0; a < 3; ++a) {
    const double u = motion[a] + axis_gain[a] * sigma * normal_(rng_);
    const double acc = u - 2.0 * z * w * rate_[a] - w * w * angle_[a];
    rate_[a] += h * acc;
    angle_[a] += h * rate_[a];
  }
}

}  // namespace abslam::sim
