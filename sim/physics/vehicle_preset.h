// Vehicle presets for the Bullet raycast vehicle. Suspension stiffness and damping are Bullet's
// per-unit-chassis-mass values (docs/simulator.md, physics): heave omega^2 = N k,
// zeta = N c / (2 sqrt(N k)). Lengths in metres in the body frame (x forward, y left, z up, origin
// at the centre of mass).
#pragma once

#include <string>

namespace abslam::sim {

struct VehiclePreset {
  std::string name;
  double mass_kg = 1300.0;
  double body_length_m = 4.5, body_width_m = 1.8, body_height_m = 1.1;
  double body_centre_up_m = 0.3;  // box centre above the centre of mass
  double front_axle_m = 1.3;      // ahead of the centre of mass
  double rear_axle_m = 1.4;       // behind it; wheelbase = front + rear
  double track_m = 1.6;
  double wheel_radius_m = 0.32;
  double suspension_rest_m = 0.40;  // hard point (at centre-of-mass height) to wheel centre
  double suspension_travel_m = 0.30;
  double heave_hz = 1.3;       // sets the stiffness
  double damping_ratio = 0.3;  // sets compression/relaxation damping
  double max_suspension_force_n = 60000.0;
  double friction_slip = 1.2;
  double roll_influence = 0.25;
  bool all_wheel_drive = false;
  double max_steer_rad = 0.6;
  double steer_rate_rad_s = 1.2;
  double max_accel_mps2 = 3.0;
  double max_decel_mps2 = 6.0;
  double max_lateral_accel_mps2 = 4.0;  // the driver slows for curves above this
  double lookahead_min_m = 4.0;
  double lookahead_per_mps = 0.6;  // pure-pursuit lookahead = min + per_mps * speed

  double wheelbase_m() const { return front_axle_m + rear_axle_m; }
  double StiffnessPerMass() const;  // Bullet k per wheel (4 wheels)
  double DampingPerMass() const;    // Bullet c per wheel
  double StaticSag() const;         // g / (4 k)
  // Height of the centre of mass above flat road at static equilibrium.
  double CentreOfMassHeight() const { return wheel_radius_m + suspension_rest_m - StaticSag(); }
  void Check() const;
};

VehiclePreset CarPreset();
VehiclePreset RobotPreset();
// "car" | "robot"; InputError naming vehicle.preset otherwise.
VehiclePreset PresetByName(const std::string& name);

}  // namespace abslam::sim
