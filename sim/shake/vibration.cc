#include "sim/shake/vibration.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "slam/util/error.h"

namespace abslam {

void VibrationOptions::Check() const {
  Require(std::isfinite(amplitude_deg) && amplitude_deg >= 0 && amplitude_deg <= 30,
          "--amp-deg: expected 0 to 30 degrees");
  Require(min_freq_hz > 0 && max_freq_hz >= min_freq_hz,
          "vibration band: expected 0 < min <= max Hz");
  Require(components >= 1, "vibration components: expected at least 1");
  Require(yaw_ratio >= 0 && roll_ratio >= 0, "vibration ratios: expected >= 0");
}

Vibration::Vibration(const VibrationOptions& o, double t_begin_s, double t_end_s) {
  o.Check();
  std::mt19937_64 rng(o.seed * 0x9E3779B97F4A7C15ull + 0x5EEDull);
  std::uniform_real_distribution<double> freq(o.min_freq_hz, o.max_freq_hz);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  std::uniform_real_distribution<double> weight(0.5, 1.0);
  for (auto& axis : axes_) {
    for (int k = 0; k < o.components; ++k) {
      const double f = freq(rng), p = phase(rng), w = weight(rng);
      axis.push_back({f, p, w});
    }
  }
  const double peaks[3] = {o.amplitude_deg, o.amplitude_deg * o.yaw_ratio,
                           o.amplitude_deg * o.roll_ratio};
  const double t1 = std::max(t_end_s, t_begin_s + 1e-3);
  for (int a = 0; a < 3; ++a) {
    double peak = 0.0;
    for (double t = t_begin_s; t <= t1 + 1e-12; t += 1e-3)
      peak = std::max(peak, std::abs(Raw(a, t)));
    peak = std::max(peak, std::abs(Raw(a, t1)));
    scale_[a] = peak > 0 ? peaks[a] * M_PI / 180.0 / peak : 0.0;
  }
}

double Vibration::Raw(int axis, double t_s) const {
  double v = 0.0;
  for (const auto& c : axes_[axis])
    v += c.weight * std::sin(2.0 * M_PI * c.freq_hz * t_s + c.phase_rad);
  return v;
}

Eigen::Vector3d Vibration::AnglesRad(double t_s) const {
  return {scale_[0] * Raw(0, t_s), scale_[1] * Raw(1, t_s), scale_[2] * Raw(2, t_s)};
}

Eigen::Matrix3d Vibration::CamFromShaken(double t_s) const {
  const Eigen::Vector3d a = AnglesRad(t_s);
  return (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace abslam
