// Bullet world with the road mesh and a btRaycastVehicle, a path-following driver (pure pursuit
// steering, PI speed) and the camera mount, stepped on fixed substeps. Frames: world z up;
// body = chassis at its centre of mass, x forward, y left, z up; camera optical x right,
// y down, z forward. Time in seconds from the start of recording (negative during warm-up).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include "sim/physics/mount_vibration.h"
#include "sim/physics/vehicle_preset.h"
#include "sim/road/road.h"
#include "sim/scenario/scenario.h"
#include "slam/geometry/rigid3.h"

namespace abslam::sim {

struct VehicleSimOptions {
  VehiclePreset preset = CarPreset();
  double speed_mps = 10.0;
  double substep_s = 1.0 / 600.0;  // <= 1/240
  int64_t warmup_steps = 900;      // substeps driven before recording starts (t = 0)
  CameraMount mount;
  MountVibrationOptions vibration;
  double gravity_mps2 = 9.81;
  void Check() const;
};

// State after one substep, read from getCenterOfMassTransform (never motion states).
struct SubstepState {
  int64_t step = 0;  // 0 = start of recording
  double t_s = 0.0;  // step * substep_s
  Rigid3d world_from_body;
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d mount_angles = Eigen::Vector3d::Zero();  // vibration roll, pitch, yaw
  Rigid3d world_from_cam;                                  // camera pose including mount vibration
  double s_m = 0.0;  // arc length of the centre of mass along the route
  double steer_rad = 0.0;
  double speed_mps = 0.0;
};

class VehicleSim {
 public:
  VehicleSim(const Road& road, const VehicleSimOptions& options)
      : VehicleSim(road, road.BuildCollision(), options) {}
  // ground: road.BuildCollision(), or Road::CollisionSoup of a BuildGeometry() already made.
  VehicleSim(const Road& road, const TriangleSoup& ground, const VehicleSimOptions& options);
  ~VehicleSim();
  VehicleSim(const VehicleSim&) = delete;
  VehicleSim& operator=(const VehicleSim&) = delete;

  // Runs the warm-up (the vehicle starts at cruise speed warmup distance before the route
  // start) up to substep `until_step` (<= 0; 0 = the start of recording) and returns that state.
  const SubstepState& Start(int64_t until_step = 0);
  // Advances one substep and returns the new state.
  const SubstepState& Step();
  const SubstepState& state() const { return state_; }

  // Fixed mount without vibration (the T_BS written to cam0/sensor.yaml).
  Rigid3d body_from_cam_nominal() const;
  Rigid3d BodyFromCam(const Eigen::Vector3d& mount_angles) const;
  const VehicleSimOptions& options() const { return options_; }

 private:
  struct Bullet;
  void Drive();
  void ReadState();

  const Road& road_;
  VehicleSimOptions options_;
  std::unique_ptr<Bullet> bt_;
  MountVibration vibration_;
  SubstepState state_;
  int64_t step_ = 0;
  double steer_ = 0.0, speed_integral_ = 0.0, s_hint_ = 0.0, s_rear_hint_ = 0.0;
  Eigen::Vector3d prev_velocity_world_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d prev_omega_world_ = Eigen::Vector3d::Zero();
};

// Options from a resolved scenario (preset, speed, mount, vibration with shake.scale).
VehicleSimOptions VehicleSimOptionsFromScenario(const Scenario& scenario, double substep_s);

}  // namespace abslam::sim
