// IMU consistency against the ground truth of the same drive: integrated gyro vs the GT rotation
// change, accelerometer vs GT acceleration minus gravity; timing plan and exposure sub-frames.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/physics/vehicle_sim.h"
#include "sim/road/road.h"
#include "sim/sensors/sensors.h"

namespace abslam::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

Eigen::Quaterniond Exp(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, w / a));
}

struct Recording {
  std::vector<ImuSample> imu;
  std::vector<BodyGroundTruth> gt;
};

Recording Record(double duration_s, bool bumpy) {
  Scenario s;
  s.name = "imu";
  s.speed_mps = 10.0;
  s.road.route = {{0, 0}, {60, 0}, {120, 15}, {200, 0}};
  s.road.bumps = bumpy ? std::vector<BumpSpec>{{30, 0.1, 0.5}, {60, 0.08, 0.6}, {90, 0.1, 0.5}}
                       : std::vector<BumpSpec>{};
  s.road.roughness_amplitude_m = bumpy ? 0.005 : 0.0;
  const SamplingPlan plan = MakeSamplingPlan(30, 200);
  const Road road(s.road.route, RoadOptionsFromScenario(s));
  VehicleSim sim(road, VehicleSimOptionsFromScenario(s, plan.substep_s()));
  sim.Start(-2);
  ImuSynthesizer synth(plan, ImuNoiseOptions{});
  Recording r;
  while (sim.state().t_s < duration_s) synth.Feed(sim.Step(), &r.imu, &r.gt);
  return r;
}

TEST(Sensors, SamplingPlanLandsOnSubsteps) {
  const SamplingPlan p = MakeSamplingPlan(30, 200);
  EXPECT_EQ(p.physics_hz, 600);
  EXPECT_EQ(p.steps_per_frame, 20);
  EXPECT_EQ(p.steps_per_imu, 3);
  EXPECT_EQ(p.TimestampNs(20), 33333333);
  EXPECT_EQ(p.TimestampNs(40), 66666667);
  EXPECT_EQ(p.TimestampNs(600), 1000000000);
  const SamplingPlan q = MakeSamplingPlan(20, 200);
  EXPECT_GE(q.physics_hz, 240);
  EXPECT_EQ(q.physics_hz % 200, 0);
  EXPECT_EQ(q.physics_hz % 20, 0);
}

TEST(Sensors, ExposureTimesAreSymmetricAndIncludeMid) {
  EXPECT_EQ(ExposureTimes(1.0, 0.0).size(), 1u);
  const auto t = ExposureTimes(1.0, 0.008);
  ASSERT_GE(t.size(), 8u);
  EXPECT_DOUBLE_EQ(t[t.size() / 2], 1.0);
  EXPECT_NEAR(t.front(), 0.996, 1e-12);
  EXPECT_NEAR(t.back(), 1.004, 1e-12);
  double mean = 0;
  for (double x : t) mean += x / double(t.size());
  EXPECT_NEAR(mean, 1.0, 1e-12);
}

TEST(Sensors, GyroIntegratesToTheGroundTruthRotation) {
  const Recording r = Record(10.0, true);
  ASSERT_GT(r.imu.size(), 1900u);
  ASSERT_EQ(r.imu.size(), r.gt.size());
  const size_t window = 20;  // 0.1 s
  double max_err_deg = 0.0, max_rot_deg = 0.0;
  for (size_t i0 = 0; i0 + window < r.imu.size(); i0 += window) {
    Eigen::Quaterniond q = r.gt[i0].world_from_body.rotation;
    for (size_t k = i0; k < i0 + window; ++k) {
      const double dt = double(r.imu[k + 1].timestamp_ns - r.imu[k].timestamp_ns) * 1e-9;
      q = q * Exp(0.5 * (r.imu[k].gyro + r.imu[k + 1].gyro) * dt);
    }
    const Eigen::Quaterniond& truth = r.gt[i0 + window].world_from_body.rotation;
    max_err_deg = std::max(max_err_deg, RotationAngle(q.conjugate() * truth) * kRadToDeg);
    max_rot_deg =
        std::max(max_rot_deg,
                 RotationAngle(r.gt[i0].world_from_body.rotation.conjugate() * truth) * kRadToDeg);
  }
  std::printf("gyro: max rotation per 0.1 s %.3f deg, max integration error %.5f deg\n",
              max_rot_deg, max_err_deg);
  EXPECT_GT(max_rot_deg, 0.5);  // the drive actually rotates (bumps, curves)
  EXPECT_LT(max_err_deg, 0.02);
}

TEST(Sensors, AccelerometerIsGroundTruthAccelerationMinusGravity) {
  const Recording r = Record(10.0, true);
  const Eigen::Vector3d g(0, 0, -9.81);
  // Velocity change over 0.1 s windows: GT velocities vs integrated specific force + gravity.
  const size_t window = 20;
  double max_err = 0.0, max_dv = 0.0;
  for (size_t i0 = 0; i0 + window < r.imu.size(); i0 += window) {
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    for (size_t k = i0; k < i0 + window; ++k) {
      const double dt = double(r.imu[k + 1].timestamp_ns - r.imu[k].timestamp_ns) * 1e-9;
      const Eigen::Vector3d a0 = r.gt[k].world_from_body.rotation * r.imu[k].accel + g;
      const Eigen::Vector3d a1 = r.gt[k + 1].world_from_body.rotation * r.imu[k + 1].accel + g;
      dv += 0.5 * (a0 + a1) * dt;
    }
    const Eigen::Vector3d truth = r.gt[i0 + window].velocity_world - r.gt[i0].velocity_world;
    max_err = std::max(max_err, (dv - truth).norm());
    max_dv = std::max(max_dv, truth.norm());
  }
  std::printf("accel: max |dv| per 0.1 s %.3f m/s, max integration error %.4f m/s\n", max_dv,
              max_err);
  EXPECT_GT(max_dv, 0.2);
  EXPECT_LT(max_err, 0.05 * max_dv);
  // Pointwise: away from bumps the sample equals R^T (a - g) with a from GT velocities.
  const Recording smooth = Record(4.0, false);
  double max_point = 0.0;
  for (size_t k = 1; k + 1 < smooth.imu.size(); ++k) {
    const double dt =
        double(smooth.imu[k + 1].timestamp_ns - smooth.imu[k - 1].timestamp_ns) * 1e-9;
    const Eigen::Vector3d a =
        (smooth.gt[k + 1].velocity_world - smooth.gt[k - 1].velocity_world) / dt;
    const Eigen::Vector3d f = smooth.gt[k].world_from_body.rotation.conjugate() * (a - g);
    max_point = std::max(max_point, (f - smooth.imu[k].accel).norm());
  }
  std::printf("accel on a smooth road: max pointwise difference %.4f m/s^2\n", max_point);
  EXPECT_LT(max_point, 0.02);
  EXPECT_NEAR(smooth.imu[100].accel.z(), 9.81, 0.05);  // reads +g at cruise on a flat road
}

TEST(Sensors, NoiseIsSeededAndSized) {
  SubstepState st;
  st.world_from_body = Rigid3d();
  const SamplingPlan plan = MakeSamplingPlan(30, 200);
  ImuNoiseOptions noise;
  noise.enabled = true;
  noise.seed = 1;
  ImuSynthesizer a(plan, noise), b(plan, noise);
  std::vector<ImuSample> ia, ib;
  std::vector<BodyGroundTruth> ga, gb;
  for (int64_t k = 0; k < 3 * 4001; ++k) {
    st.step = k;
    st.t_s = double(k) / plan.physics_hz;
    a.Feed(st, &ia, &ga);
    b.Feed(st, &ib, &gb);
  }
  ASSERT_EQ(ia.size(), ib.size());
  double sum2 = 0;
  for (size_t i = 0; i < ia.size(); ++i) {
    EXPECT_EQ(ia[i].gyro, ib[i].gyro);
    sum2 += (ia[i].gyro - ga[i].gyro_bias).squaredNorm() / 3.0;
  }
  const double expected = noise.gyro_noise_density * std::sqrt(200.0);
  EXPECT_NEAR(std::sqrt(sum2 / ia.size()), expected, 0.05 * expected);
}

}  // namespace
}  // namespace abslam::sim
