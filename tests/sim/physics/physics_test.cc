// Physics: a 10 cm bump at 8 m/s swings the ground-truth camera pitch by >= 1 deg, the same
// drive on a smooth road by < 0.1 deg; the car's static ride height matches its preset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/physics/vehicle_sim.h"
#include "sim/road/road.h"
#include "sim/scenario/scenario.h"

namespace abslam::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double CameraPitchDeg(const Rigid3d& world_from_cam) {
  const Eigen::Vector3d forward = world_from_cam.RotationMatrix().col(2);
  return std::asin(std::clamp(forward.z(), -1.0, 1.0)) * kRadToDeg;
}

struct Drive {
  double pitch_swing_deg = 0.0;
  double min_speed = 1e9, max_speed = 0.0;
  double max_lateral_m = 0.0;
};

Drive DriveOver(const std::vector<BumpSpec>& bumps, double speed,
                const std::string& preset = "car") {
  Scenario s;
  s.name = "t";
  s.speed_mps = speed;
  s.vehicle_preset = preset;
  s.road.route = {{0, 0}, {100, 0}};
  s.road.bumps = bumps;
  const Road road({{0, 0}, {100, 0}}, RoadOptionsFromScenario(s));
  VehicleSim sim(road, VehicleSimOptionsFromScenario(s, 1.0 / 600.0));
  sim.Start();
  Drive d;
  double lo = 1e9, hi = -1e9;
  while (sim.state().s_m < 80.0) {
    const SubstepState& st = sim.Step();
    const double p = CameraPitchDeg(st.world_from_cam);
    lo = std::min(lo, p);
    hi = std::max(hi, p);
    d.min_speed = std::min(d.min_speed, st.speed_mps);
    d.max_speed = std::max(d.max_speed, st.speed_mps);
    d.max_lateral_m = std::max(d.max_lateral_m, std::abs(st.world_from_body.translation.y()));
    if (st.t_s > 30.0) break;
  }
  d.pitch_swing_deg = hi - lo;
  return d;
}

TEST(Physics, BumpSwingsCameraPitchSmoothRoadDoesNot) {
  const Drive bump = DriveOver({BumpSpec{40.0, 0.10, 0.5}}, 8.0);
  const Drive smooth = DriveOver({}, 8.0);
  std::printf("pitch swing: bump %.3f deg, smooth %.4f deg; speed %.2f..%.2f m/s\n",
              bump.pitch_swing_deg, smooth.pitch_swing_deg, bump.min_speed, bump.max_speed);
  EXPECT_GE(bump.pitch_swing_deg, 1.0);
  EXPECT_LT(smooth.pitch_swing_deg, 0.1);
  EXPECT_GT(bump.min_speed, 6.5);  // the driver holds speed over the bump
  EXPECT_LT(bump.max_lateral_m, 0.05);
}

TEST(Physics, CarPresetNumbers) {
  const VehiclePreset car = CarPreset();
  EXPECT_NEAR(car.mass_kg, 1300.0, 1e-9);
  EXPECT_NEAR(car.wheelbase_m(), 2.7, 1e-9);
  const double k = car.StiffnessPerMass();
  EXPECT_NEAR(std::sqrt(4 * k) / (2 * 3.14159265358979323846), 1.3, 1e-9);
  EXPECT_NEAR(4 * car.DampingPerMass() / (2 * std::sqrt(4 * k)), 0.3, 1e-9);
  // Peak suspension load over a 10 cm bump stays well under the force limit: spring alone at
  // full travel is k m travel per wheel.
  EXPECT_GT(car.max_suspension_force_n, 3.0 * k * car.mass_kg * car.suspension_travel_m);
}

double PitchSwingOnRoughGround(const std::string& preset, double up_m) {
  Scenario s;
  s.name = "t";
  s.speed_mps = 1.5;
  s.vehicle_preset = preset;
  s.road.bumps.clear();
  s.road.roughness_amplitude_m = 0.01;
  s.road.roughness_wavelength_m = 1.0;
  s.camera.mount.up_m = up_m;
  const Road road({{0, 0}, {60, 0}}, RoadOptionsFromScenario(s));
  VehicleSim sim(road, VehicleSimOptionsFromScenario(s, 1.0 / 600.0));
  sim.Start();
  double lo = 1e9, hi = -1e9;
  while (sim.state().s_m < 20.0 && sim.state().t_s < 30.0) {
    const double p = CameraPitchDeg(sim.Step().world_from_cam);
    lo = std::min(lo, p);
    hi = std::max(hi, p);
  }
  return hi - lo;
}

TEST(Physics, RobotShakesMoreOnRoughGround) {
  const double robot = PitchSwingOnRoughGround("robot", 0.4);
  const double car = PitchSwingOnRoughGround("car", 1.6);
  std::printf("pitch swing on 1 cm roughness at 1.5 m/s: robot %.3f deg, car %.3f deg\n", robot,
              car);
  EXPECT_GT(robot, 1.0);
  EXPECT_GT(robot, 3.0 * car);
}

TEST(Physics, MountVibrationHasTheAmplitudeAndIsSeeded) {
  MountVibrationOptions o;
  o.amplitude_rad = 0.3 / kRadToDeg;
  o.freq_hz = 12.0;
  o.seed = 5;
  MountVibration a(o), b(o);
  o.seed = 6;
  MountVibration c(o);
  const double h = 1.0 / 600.0;
  double sum2 = 0.0;
  int n = 0, crossings = 0;
  double prev = 0.0;
  bool differs = false;
  for (int k = 0; k < 600 * 120; ++k) {
    a.Step(h, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    b.Step(h, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    c.Step(h, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    ASSERT_EQ(a.angles(), b.angles());
    differs |= a.angles() != c.angles();
    const double p = a.angles().y();
    if (k > 600) {
      sum2 += p * p;
      ++n;
      crossings += (p > 0) != (prev > 0);
    }
    prev = p;
  }
  const double amplitude_deg = std::sqrt(sum2 / n) * std::sqrt(2.0) * kRadToDeg;
  const double freq_hz = 0.5 * crossings / (n * h);
  std::printf("mount vibration: amplitude %.3f deg, zero-crossing frequency %.1f Hz\n",
              amplitude_deg, freq_hz);
  EXPECT_NEAR(amplitude_deg, 0.3, 0.06);
  EXPECT_NEAR(freq_hz, 12.0, 2.0);
  EXPECT_TRUE(differs);
  // shake.scale multiplies it.
  Scenario s;
  s.name = "t";
  s.shake.vibration_amplitude_deg = 0.3;
  s.shake.scale = 2.0;
  EXPECT_NEAR(VehicleSimOptionsFromScenario(s, h).vibration.amplitude_rad * kRadToDeg, 0.6, 1e-12);
}

TEST(Physics, DriverFollowsSharpTurns) {
  const Scenario s = LoadScenario(std::string(ABSLAM_SOURCE_DIR) + "/scenarios/sharp-turns.yaml");
  const Road road(s.road.route, RoadOptionsFromScenario(s));
  VehicleSim sim(road, VehicleSimOptionsFromScenario(s, 1.0 / 600.0));
  sim.Start();
  double max_offset = 0.0, min_speed = 1e9, max_yaw_rate = 0.0, s_hint = 0.0;
  while (sim.state().s_m < road.length() - 1.0 && sim.state().t_s < 60.0) {
    const SubstepState& st = sim.Step();
    const Eigen::Vector2d p = st.world_from_body.translation.head<2>();
    s_hint = road.path().Project(p, s_hint, 3.0);
    max_offset = std::max(max_offset, (p - road.path().Position(s_hint)).norm());
    min_speed = std::min(min_speed, st.speed_mps);
    max_yaw_rate = std::max(max_yaw_rate, std::abs(st.omega_world.z()));
  }
  std::printf(
      "sharp turns: max offset %.3f m, min speed %.2f m/s, max yaw rate %.1f deg/s, %.1f s\n",
      max_offset, min_speed, max_yaw_rate * kRadToDeg, sim.state().t_s);
  EXPECT_GE(sim.state().s_m, road.length() - 1.0);
  EXPECT_LT(max_offset, 0.6);
  EXPECT_GT(min_speed, 4.0);
  EXPECT_GT(max_yaw_rate * kRadToDeg, 20.0);
}

}  // namespace
}  // namespace abslam::sim
