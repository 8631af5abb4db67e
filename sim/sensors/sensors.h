// Sensor sampling on top of the physics substeps: the timing plan (camera frames and IMU samples
// land on exact substeps), camera poses at mid-exposure and the sub-frame poses of an exposure
// (lerp + slerp between substeps), the IMU (body frame: angular rate and specific force including
// gravity; optional white noise + bias random walk) and EuRoC body ground truth. Timestamps are
// int64 ns from the start of recording; world z up.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "sim/physics/vehicle_sim.h"
#include "sim/scenario/scenario.h"
#include "slam/geometry/rigid3.h"

namespace abslam::sim {

// Physics rate = a multiple of lcm(camera fps, IMU rate) of at least 240 Hz.
struct SamplingPlan {
  int physics_hz = 600;
  int steps_per_frame = 20;
  int steps_per_imu = 3;
  double substep_s() const { return 1.0 / physics_hz; }
  int64_t TimestampNs(int64_t step) const;  // round(step * 1e9 / physics_hz)
};
// InputError naming camera.fps / imu.rate_hz when no plan up to 4800 Hz exists.
SamplingPlan MakeSamplingPlan(int camera_fps, int imu_rate_hz);

// One camera frame: the pose it was rendered from at mid-exposure and the sub-frame poses.
struct CameraSample {
  int64_t index = 0;
  int64_t timestamp_ns = 0;
  Rigid3d world_from_cam;               // at mid-exposure, exactly the rendered pose
  std::vector<Rigid3d> exposure_poses;  // 1 when exposure is 0, else >= 9, symmetric in time
  double s_m = 0.0;
};

struct ImuSample {
  int64_t timestamp_ns = 0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, body frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // specific force, m/s^2, body frame
};

struct BodyGroundTruth {
  int64_t timestamp_ns = 0;
  Rigid3d world_from_body;
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
};

// Keeps the recent substep states; answers poses at any time inside the window.
class StateHistory {
 public:
  void Push(const SubstepState& state) { states_.push_back(state); }
  // Drops states older than t_s minus one substep.
  void TrimBefore(double t_s);
  bool Covers(double t_s) const { return !states_.empty() && states_.back().t_s >= t_s - 1e-12; }
  const SubstepState& back() const { return states_.back(); }
  // Camera pose at time t_s (lerp + slerp between the bracketing substeps).
  Rigid3d CameraAt(double t_s) const;
  const SubstepState* AtStep(int64_t step) const;

 private:
  std::deque<SubstepState> states_;
};

// Sub-frame times of an exposure of `exposure_s` around t_mid: 1 sample when exposure is 0,
// else an odd count >= 9 spread uniformly over [t_mid - T/2, t_mid + T/2] (mid included).
std::vector<double> ExposureTimes(double t_mid_s, double exposure_s);

struct ImuNoiseOptions {
  bool enabled = false;
  double gyro_noise_density = 1.6968e-4, gyro_random_walk = 1.9393e-5;
  double accel_noise_density = 2.0e-3, accel_random_walk = 3.0e-3;
  uint64_t seed = 0;
};

// Turns substep states into IMU samples and body GT at the IMU rate. The acceleration at
// substep k is the central difference (v[k+1] - v[k-1]) / 2h, so sample k is emitted once
// state k+1 is known.
class ImuSynthesizer {
 public:
  ImuSynthesizer(const SamplingPlan& plan, const ImuNoiseOptions& noise,
                 double gravity_mps2 = 9.81);
  // Feed every substep state in order (from step 0 on). Appends finished samples.
  void Feed(const SubstepState& state, std::vector<ImuSample>* imu,
            std::vector<BodyGroundTruth>* gt);

 private:
  SamplingPlan plan_;
  ImuNoiseOptions noise_;
  double gravity_;
  std::deque<SubstepState> window_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
};

ImuNoiseOptions ImuNoiseFromScenario(const Scenario& scenario);

}  // namespace abslam::sim
