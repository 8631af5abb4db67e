// Bullet (double-precision build) world stepped with stepSimulation(h, 0): exactly one internal
// step per call. Bullet's chassis frame is its default vehicle convention (x right, y forward,
// z up); the body frame reported outside is x forward, y left, z up.
#include "sim/physics/vehicle_sim.h"

#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>
#include <BulletDynamics/Vehicle/btRaycastVehicle.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <future>

#include "slam/util/error.h"

namespace abslam::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

const btCollisionObject* g_ground_object = nullptr;
// The ground's internal-edge info is generated on a thread of its own (~40 ms of set-up off the
// critical path): only chassis-ground contacts read it (the wheels are raycasts), and they wait.
const std::shared_future<void>* g_edge_info_ready = nullptr;

bool AdjustInternalEdges(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int part0,
                         int index0, const btCollisionObjectWrapper* w1, int part1, int index1) {
  if (g_edge_info_ready != nullptr) g_edge_info_ready->wait();
  if (w1->getCollisionObject() == g_ground_object) {
    btAdjustInternalEdgeContacts(cp, w1, w0, part1, index1);
  } else if (w0->getCollisionObject() == g_ground_object) {
    btAdjustInternalEdgeContacts(cp, w0, w1, part0, index0);
  }
  return true;
}

Eigen::Matrix3d ChassisFromBody() {
  Eigen::Matrix3d r;
  r << 0, -1, 0,  //
      1, 0, 0,    //
      0, 0, 1;
  return r;
}

Eigen::Vector3d ToEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void VehicleSimOptions::Check() const {
  preset.Check();
  vibration.Check();
  Require(substep_s > 0.0 && substep_s <= 1.0 / 240.0 + 1e-12,
          "physics substep: expected <= 1/240 s");
  Require(speed_mps > 0.0, "vehicle.speed_mps: expected > 0");
  Require(warmup_steps >= 0, "warm-up: expected >= 0 substeps");
}

struct VehicleSim::Bullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<double> vertices;  // kept alive: Bullet references them
  std::vector<int> indices;
  std::unique_ptr<btTriangleIndexVertexArray> mesh;
  std::unique_ptr<btBvhTriangleMeshShape> ground_shape;
  std::unique_ptr<btTriangleInfoMap> edge_info;
  std::unique_ptr<btRigidBody> ground;
  std::unique_ptr<btBoxShape> box;
  std::unique_ptr<btCompoundShape> chassis_shape;
  std::unique_ptr<btRigidBody> chassis;
  std::unique_ptr<btDefaultVehicleRaycaster> raycaster;
  std::unique_ptr<btRaycastVehicle> vehicle;
  std::shared_future<void> edge_info_ready;  // last: finished before the shape and map go

  ~Bullet() {
    if (edge_info_ready.valid()) edge_info_ready.wait();
    if (g_edge_info_ready == &edge_info_ready) g_edge_info_ready = nullptr;
    if (vehicle) world.removeVehicle(vehicle.get());
    if (chassis) world.removeRigidBody(chassis.get());
    if (ground) world.removeRigidBody(ground.get());
    if (g_ground_object == ground.get()) g_ground_object = nullptr;
  }
};

VehicleSimOptions VehicleSimOptionsFromScenario(const Scenario& s, double substep_s) {
  VehicleSimOptions o;
  o.preset = PresetByName(s.vehicle_preset);
  o.speed_mps = s.speed_mps;
  o.substep_s = substep_s;
  o.warmup_steps = int64_t(std::llround(1.5 / substep_s));
  o.mount = s.camera.mount;
  o.vibration.amplitude_rad = s.shake.vibration_amplitude_deg * kPi / 180.0 * s.shake.scale;
  o.vibration.freq_hz = s.shake.vibration_freq_hz;
  o.vibration.seed = s.seed;
  return o;
}

VehicleSim::VehicleSim(const Road& road, const TriangleSoup& soup, const VehicleSimOptions& options)
    : road_(road),
      options_(options),
      bt_(std::make_unique<Bullet>()),
      vibration_(options.vibration) {
  options_.Check();
  const VehiclePreset& p = options_.preset;
  Bullet& b = *bt_;
  b.world.setGravity(btVector3(0, 0, -options_.gravity_mps2));

  // Ground: the road triangles (same vertices as the render mesh).
  for (const auto& v : soup.vertices) b.vertices.insert(b.vertices.end(), {v.x(), v.y(), v.z()});
  b.indices.assign(soup.indices.begin(), soup.indices.end());
  btIndexedMesh part;
  part.m_numTriangles = int(b.indices.size() / 3);
  part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(b.indices.data());
  part.m_triangleIndexStride = 3 * sizeof(int);
  part.m_numVertices = int(soup.vertices.size());
  part.m_vertexBase = reinterpret_cast<const unsigned char*>(b.vertices.data());
  part.m_vertexStride = 3 * sizeof(double);
  part.m_indexType = PHY_INTEGER;
  part.m_vertexType = PHY_DOUBLE;
  b.mesh = std::make_unique<btTriangleIndexVertexArray>();
  b.mesh->addIndexedMesh(part, PHY_INTEGER);
  b.ground_shape = std::make_unique<btBvhTriangleMeshShape>(b.mesh.get(), true);
  b.ground_shape->setMargin(0.0);
  b.edge_info = std::make_unique<btTriangleInfoMap>();
  // Reads the BVH only, as the wheels' raycasts do meanwhile.
  b.edge_info_ready =
      std::async(std::launch::async, [shape = b.ground_shape.get(), map = b.edge_info.get()] {
        btGenerateInternalEdgeInfo(shape, map);
      }).share();
  b.ground = std::make_unique<btRigidBody>(0.0, nullptr, b.ground_shape.get());
  b.ground->setCollisionFlags(b.ground->getCollisionFlags() |
                              btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
  b.world.addRigidBody(b.ground.get());
  g_ground_object = b.ground.get();
  g_edge_info_ready = &b.edge_info_ready;
  gContactAddedCallback = AdjustInternalEdges;

  // Chassis: a box lifted above the centre of mass (compound trick), Bullet frame x right,
  // y forward, z up.
  b.box = std::make_unique<btBoxShape>(
      btVector3(p.body_width_m / 2, p.body_length_m / 2, p.body_height_m / 2));
  b.chassis_shape = std::make_unique<btCompoundShape>();
  btTransform child;
  child.setIdentity();
  child.setOrigin(btVector3(0, 0, p.body_centre_up_m));
  b.chassis_shape->addChildShape(child, b.box.get());
  btVector3 inertia(0, 0, 0);
  b.box->calculateLocalInertia(p.mass_kg, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(p.mass_kg, nullptr, b.chassis_shape.get(), inertia);
  b.chassis = std::make_unique<btRigidBody>(info);
  b.chassis->setActivationState(DISABLE_DEACTIVATION);
  b.chassis->setDamping(0.0, 0.0);

  // Start pose: on the path, warm-up distance before the route start, at static ride height.
  const double s0 = -double(options_.warmup_steps) * options_.substep_s * options_.speed_mps;
  const Eigen::Vector2d c = road.path().Position(s0), t = road.path().Tangent(s0);
  const double heading = std::atan2(t.y(), t.x());
  btTransform start;
  start.setIdentity();
  start.setOrigin(btVector3(c.x(), c.y(), road.SurfaceHeight(s0, 0.0) + p.CentreOfMassHeight()));
  start.setRotation(btQuaternion(btVector3(0, 0, 1), heading - kPi / 2));
  b.chassis->setCenterOfMassTransform(start);
  b.chassis->setLinearVelocity(btVector3(t.x(), t.y(), 0.0) * options_.speed_mps);
  b.world.addRigidBody(b.chassis.get());
  s_hint_ = s0;
  s_rear_hint_ = s0 - p.rear_axle_m;

  btRaycastVehicle::btVehicleTuning tuning;
  tuning.m_suspensionStiffness = p.StiffnessPerMass();
  tuning.m_suspensionCompression = p.DampingPerMass();
  tuning.m_suspensionDamping = p.DampingPerMass();
  tuning.m_maxSuspensionTravelCm = p.suspension_travel_m * 100.0;
  tuning.m_frictionSlip = p.friction_slip;
  tuning.m_maxSuspensionForce = p.max_suspension_force_n;
  b.raycaster = std::make_unique<btDefaultVehicleRaycaster>(&b.world);
  b.vehicle = std::make_unique<btRaycastVehicle>(tuning, b.chassis.get(), b.raycaster.get());
  b.vehicle->setCoordinateSystem(0, 2, 1);
  const btVector3 down(0, 0, -1), axle(1, 0, 0);
  const double hx = p.track_m / 2;
  const btVector3 hard_points[4] = {{-hx, p.front_axle_m, 0},
                                    {hx, p.front_axle_m, 0},
                                    {-hx, -p.rear_axle_m, 0},
                                    {hx, -p.rear_axle_m, 0}};
  for (int i = 0; i < 4; ++i) {
    btWheelInfo& w = b.vehicle->addWheel(hard_points[i], down, axle, p.suspension_rest_m,
                                         p.wheel_radius_m, tuning, i < 2);
    w.m_rollInfluence = p.roll_influence;
  }
  b.world.addVehicle(b.vehicle.get());
  prev_velocity_world_ = ToEigen(b.chassis->getLinearVelocity());
  prev_omega_world_ = Eigen::Vector3d::Zero();
  step_ = -options_.warmup_steps;
  ReadState();
}

VehicleSim::~VehicleSim() = default;

Rigid3d VehicleSim::BodyFromCam(const Eigen::Vector3d& a) const {
  const VehiclePreset& p = options_.preset;
  const Eigen::Vector3d p_cam(options_.mount.forward_m, 0.0,
                              options_.mount.up_m - p.CentreOfMassHeight());
  Eigen::Matrix3d body_from_optical;
  body_from_optical << 0, 0, 1,  //
      -1, 0, 0,                  //
      0, -1, 0;
  const double pitch_down = -options_.mount.pitch_deg * kPi / 180.0;
  const Eigen::Matrix3d mount =
      Eigen::AngleAxisd(pitch_down, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d vib = (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  return Rigid3d(Eigen::Matrix3d(mount * vib * body_from_optical), p_cam);
}

Rigid3d VehicleSim::body_from_cam_nominal() const { return BodyFromCam(Eigen::Vector3d::Zero()); }

void VehicleSim::Drive() {
  const VehiclePreset& p = options_.preset;
  btRaycastVehicle& v = *bt_->vehicle;
  const Eigen::Matrix3d r = state_.world_from_body.RotationMatrix();
  Eigen::Vector3d fwd3 = r.col(0);
  Eigen::Vector2d fwd(fwd3.x(), fwd3.y());
  fwd.normalize();
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  const Eigen::Vector2d com(state_.world_from_body.translation.x(),
                            state_.world_from_body.translation.y());
  const Eigen::Vector2d rear = com - p.rear_axle_m * fwd;
  const double v_fwd = state_.velocity_world.dot(fwd3);

  // Pure pursuit from the rear axle.
  const RoadPath& path = road_.path();
  s_rear_hint_ = path.Project(rear, s_rear_hint_, 3.0);
  const double lookahead = p.lookahead_min_m + p.lookahead_per_mps * std::max(0.0, v_fwd);
  const Eigen::Vector2d d = path.Position(s_rear_hint_ + lookahead) - rear;
  const double alpha = std::atan2(d.dot(left), d.dot(fwd));
  double steer = std::atan2(2.0 * p.wheelbase_m() * std::sin(alpha), d.norm());
  steer = std::clamp(steer, -p.max_steer_rad, p.max_steer_rad);
  const double max_delta = p.steer_rate_rad_s * options_.substep_s;
  steer_ += std::clamp(steer - steer_, -max_delta, max_delta);
  v.setSteeringValue(steer_, 0);
  v.setSteeringValue(steer_, 1);

  // Speed: cruise, slowed for the sharpest curvature in the next couple of seconds.
  double kappa = 0.0;
  const double horizon = std::max(10.0, 2.0 * options_.speed_mps);
  for (double s = state_.s_m; s <= state_.s_m + horizon; s += 1.0)
    kappa = std::max(kappa, std::abs(path.Curvature(s)));
  double target = options_.speed_mps;
  if (kappa > 1e-6) target = std::min(target, std::sqrt(p.max_lateral_accel_mps2 / kappa));
  const double error = target - v_fwd;
  speed_integral_ = std::clamp(speed_integral_ + error * options_.substep_s, -3.0, 3.0);
  const double accel =
      std::clamp(1.5 * error + 0.4 * speed_integral_, -p.max_decel_mps2, p.max_accel_mps2);
  const double force = p.mass_kg * accel;
  for (int i = 0; i < 4; ++i) {
    // Braking acts on all four wheels, so does all-wheel drive; else the rear pair drives.
    double f = 0.0;
    if (force < 0.0 || p.all_wheel_drive) {
      f = force / 4.0;
    } else if (i >= 2) {
      f = force / 2.0;
    }
    v.applyEngineForce(f, i);
    v.setBrake(0.0, i);
  }
}

void VehicleSim::ReadState() {
  const btRigidBody& c = *bt_->chassis;
  const btTransform& x = c.getCenterOfMassTransform();
  const btQuaternion q = x.getRotation();
  const Eigen::Quaterniond world_from_chassis(q.w(), q.x(), q.y(), q.z());
  const Eigen::Matrix3d r = world_from_chassis.toRotationMatrix() * ChassisFromBody();
  state_.step = step_;
  state_.t_s = double(step_) * options_.substep_s;
  state_.world_from_body = Rigid3d(r, ToEigen(x.getOrigin()));
  state_.velocity_world = ToEigen(c.getLinearVelocity());
  state_.omega_world = ToEigen(c.getAngularVelocity());
  const Eigen::Vector2d com(x.getOrigin().x(), x.getOrigin().y());
  s_hint_ = road_.path().Project(com, s_hint_, 3.0);
  state_.s_m = s_hint_;
  state_.steer_rad = steer_;
  state_.speed_mps = state_.velocity_world.norm();
  state_.mount_angles = vibration_.angles();
  state_.world_from_cam = state_.world_from_body * BodyFromCam(state_.mount_angles);
}

const SubstepState& VehicleSim::Step() {
  Drive();
  bt_->world.stepSimulation(options_.substep_s, 0);
  ++step_;
  const Eigen::Vector3d v = ToEigen(bt_->chassis->getLinearVelocity());
  const Eigen::Vector3d w = ToEigen(bt_->chassis->getAngularVelocity());
  const btQuaternion q = bt_->chassis->getCenterOfMassTransform().getRotation();
  const Eigen::Matrix3d body_from_world =
      (Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix() * ChassisFromBody())
          .transpose();
  vibration_.Step(options_.substep_s,
                  body_from_world * (w - prev_omega_world_) / options_.substep_s,
                  body_from_world * (v - prev_velocity_world_) / options_.substep_s);
  prev_velocity_world_ = v;
  prev_omega_world_ = w;
  ReadState();
  return state_;
}

const SubstepState& VehicleSim::Start(int64_t until_step) {
  while (step_ < until_step) Step();
  return state_;
}

}  // namespace abslam::sim
