// Sampling plan, pose interpolation, exposure sub-frames, IMU synthesis with optional noise.
#include "sim/sensors/sensors.h"

#include <cmath>
#include <numeric>

#include "slam/util/error.h"

namespace abslam::sim {

int64_t SamplingPlan::TimestampNs(int64_t step) const {
  const int64_t num = step * 2000000000LL + (step >= 0 ? physics_hz : -physics_hz);
  return num / (2LL * physics_hz);
}

SamplingPlan MakeSamplingPlan(int camera_fps, int imu_rate_hz) {
  Require(camera_fps > 0, "camera.fps: expected a positive integer");
  Require(imu_rate_hz > 0, "imu.rate_hz: expected a positive integer");
  const int base = std::lcm(camera_fps, imu_rate_hz);
  int rate = base;
  while (rate < 240) rate += base;
  if (rate > 4800) {
    throw InputError(
        "camera.fps / imu.rate_hz: expected rates whose least common multiple is at most 4800 Hz "
        "(got " +
        std::to_string(camera_fps) + " fps and " + std::to_string(imu_rate_hz) + " Hz)");
  }
  SamplingPlan plan;
  plan.physics_hz = rate;
  plan.steps_per_frame = rate / camera_fps;
  plan.steps_per_imu = rate / imu_rate_hz;
  return plan;
}

void StateHistory::TrimBefore(double t_s) {
  while (states_.size() > 2 && states_[1].t_s < t_s) states_.pop_front();
}

const SubstepState* StateHistory::AtStep(int64_t step) const {
  if (states_.empty()) return nullptr;
  const int64_t i = step - states_.front().step;
  if (i < 0 || i >= int64_t(states_.size())) return nullptr;
  return &states_[size_t(i)];
}

Rigid3d StateHistory::CameraAt(double t_s) const {
  Require(!states_.empty(), "StateHistory: no states");
  if (t_s <= states_.front().t_s) return states_.front().world_from_cam;
  if (t_s >= states_.back().t_s) return states_.back().world_from_cam;
  const double h = states_[1].t_s - states_[0].t_s;
  size_t i = size_t(std::floor((t_s - states_.front().t_s) / h));
  i = std::min(i, states_.size() - 2);
  const SubstepState &a = states_[i], &b = states_[i + 1];
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  if (f <= 1e-12) return a.world_from_cam;
  if (f >= 1.0 - 1e-12) return b.world_from_cam;
  const Eigen::Quaterniond q = a.world_from_cam.rotation.slerp(f, b.world_from_cam.rotation);
  const Eigen::Vector3d t =
      (1.0 - f) * a.world_from_cam.translation + f * b.world_from_cam.translation;
  return Rigid3d(q, t);
}

std::vector<double> ExposureTimes(double t_mid_s, double exposure_s) {
  if (exposure_s <= 0.0) return {t_mid_s};
  const int n = 9;
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[size_t(i)] = t_mid_s + exposure_s * (double(i) / (n - 1) - 0.5);
  t[n / 2] = t_mid_s;
  return t;
}

ImuNoiseOptions ImuNoiseFromScenario(const Scenario& s) {
  ImuNoiseOptions o;
  o.enabled = s.imu.noise;
  o.gyro_noise_density = s.imu.gyro_noise_density;
  o.gyro_random_walk = s.imu.gyro_random_walk;
  o.accel_noise_density = s.imu.accel_noise_density;
  o.accel_random_walk = s.imu.accel_random_walk;
  o.seed = s.seed;
  return o;
}

ImuSynthesizer::ImuSynthesizer(const SamplingPlan& plan, const ImuNoiseOptions& noise,
                               double gravity_mps2)
    : plan_(plan),
      noise_(noise),
      gravity_(gravity_mps2),
      rng_(noise.seed * 0xA0761D6478BD642Full + 0x494D55ull) {}

void ImuSynthesizer::Feed(const SubstepState& state, std::vector<ImuSample>* imu,
                          std::vector<BodyGroundTruth>* gt) {
  window_.push_back(state);
  while (window_.size() > 3) window_.pop_front();
  if (window_.size() < 3) return;
  const SubstepState &prev = window_[0], &cur = window_[1], &next = window_[2];
  if (cur.step < 0 || cur.step % plan_.steps_per_imu != 0) return;
  const double h = plan_.substep_s();
  const Eigen::Matrix3d body_from_world = cur.world_from_body.RotationMatrix().transpose();
  const Eigen::Vector3d a_world = (next.velocity_world - prev.velocity_world) / (2.0 * h);
  ImuSample s;
  s.timestamp_ns = plan_.TimestampNs(cur.step);
  s.gyro = body_from_world * cur.omega_world;
  s.accel = body_from_world * (a_world - Eigen::Vector3d(0.0, 0.0, -gravity_));
  BodyGroundTruth g;
  g.timestamp_ns = s.timestamp_ns;
  g.world_from_body = cur.world_from_body;
  g.velocity_world = cur.velocity_world;
  if (noise_.enabled) {
    const double dt = plan_.steps_per_imu * h;
    for (int i = 0; i < 3; ++i) {
      s.gyro[i] += gyro_bias_[i] + noise_.gyro_noise_density / std::sqrt(dt) * normal_(rng_);
      s.accel[i] += accel_bias_[i] + noise_.accel_noise_density / std::sqrt(dt) * normal_(rng_);
    }
    g.gyro_bias = gyro_bias_;
    g.accel_bias = accel_bias_;
    for (int i = 0; i < 3; ++i) {
      gyro_bias_[i] += noise_.gyro_random_walk * std::sqrt(dt) * normal_(rng_);
      accel_bias_[i] += noise_.accel_random_walk * std::sqrt(dt) * normal_(rng_);
    }
  }
  imu->push_back(s);
  gt->push_back(g);
}

}  // namespace abslam::sim
