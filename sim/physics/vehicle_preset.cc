// Preset numbers (docs/simulator.md, physics): car of 1300 kg, 2.7 m wheelbase, 1.3 Hz heave,
// zeta 0.3, force limit far above a 10 cm bump's load; robot: 30 kg, 10 cm wheels, stiff.
#include "sim/physics/vehicle_preset.h"

#include <cmath>

#include "slam/util/error.h"

namespace abslam::sim {

namespace {
constexpr double kG = 9.81;
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double VehiclePreset::StiffnessPerMass() const {
  const double w = 2.0 * kPi * heave_hz;
  return w * w / 4.0;
}

double VehiclePreset::DampingPerMass() const {
  const double w = 2.0 * kPi * heave_hz;
  return damping_ratio * 2.0 * w / 4.0;
}

double VehiclePreset::StaticSag() const { return kG / (4.0 * StiffnessPerMass()); }

void VehiclePreset::Check() const {
  Require(mass_kg > 0 && wheel_radius_m > 0 && suspension_rest_m > 0,
          "vehicle preset: expected positive sizes");
  Require(StaticSag() < suspension_rest_m,
          "vehicle preset: static sag exceeds the suspension rest length");
  Require(suspension_travel_m < suspension_rest_m,
          "vehicle preset: travel must be below the rest length");
}

VehiclePreset CarPreset() {
  VehiclePreset p;
  p.name = "car";
  return p;  // the struct defaults are the car
}

VehiclePreset RobotPreset() {
  VehiclePreset p;
  p.name = "robot";
  p.mass_kg = 30.0;
  p.body_length_m = 0.7;
  p.body_width_m = 0.5;
  p.body_height_m = 0.3;
  p.body_centre_up_m = 0.1;
  p.front_axle_m = 0.25;
  p.rear_axle_m = 0.25;
  p.track_m = 0.46;
  p.wheel_radius_m = 0.08;
  p.suspension_rest_m = 0.06;
  p.suspension_travel_m = 0.04;
  p.heave_hz = 3.2;
  p.damping_ratio = 0.25;
  p.max_suspension_force_n = 3000.0;
  p.friction_slip = 1.2;
  p.roll_influence = 0.5;
  p.all_wheel_drive = true;
  p.max_steer_rad = 0.7;
  p.steer_rate_rad_s = 3.0;
  p.max_accel_mps2 = 2.0;
  p.max_decel_mps2 = 4.0;
  p.max_lateral_accel_mps2 = 2.0;
  p.lookahead_min_m = 1.0;
  p.lookahead_per_mps = 0.8;
  return p;
}

VehiclePreset PresetByName(const std::string& name) {
  if (name == "car") return CarPreset();
  if (name == "robot") return RobotPreset();
  throw InputError("vehicle.preset: expected one of: car, robot (got '" + name + "')");
}

}  // namespace abslam::sim
