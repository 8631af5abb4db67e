// The road surface: centreline path (world frame: origin at the route start, x along the start
// tangent, z up), cosine speed bumps across the full width, seeded band-limited roughness, kerbs,
// sidewalks and the surrounding ground. One height function feeds both the triangle mesh the
// wheels hit (Bullet) and the render mesh, which share the same vertices. Metres.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/geometry/road_geometry.h"
#include "sim/road/road_path.h"
#include "sim/scenario/scenario.h"

namespace abslam::sim {

struct RoadOptions {
  double width_m = 7.0;
  double roughness_amplitude_m = 0.0;  // already multiplied by shake.scale
  double roughness_wavelength_m = 2.0;
  std::vector<BumpSpec> bumps;  // heights already multiplied by shake.scale
  uint64_t seed = 0;
  double before_start_m = 40.0;  // straight road built behind the route start
  double after_end_m = 80.0;     // straight road built past the route end (seen ahead)
  // Closed route (RoadPath): no ends are built, s wraps, the roughness is periodic over a lap.
  bool closed = false;
  double kerb_height_m = 0.12;
  double sidewalk_width_m = 2.0;
  double surface_grain = 1.0;  // RoadGeometry::surface_grain
  void Check() const;
};

// Triangles shared by rendering and collision, in double precision.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<uint32_t> indices;
};

class Road {
 public:
  // Route waypoints in scenario coordinates; they are moved into the world frame above.
  // Throws InputError when a bump lies past the end of the smoothed route.
  Road(const std::vector<Eigen::Vector2d>& route, const RoadOptions& options);

  const RoadPath& path() const { return path_; }
  const RoadOptions& options() const { return options_; }
  double length() const { return path_.length(); }

  double BumpHeight(double s) const;
  double RoughnessHeight(double s, double d) const;
  // Carriageway surface height at arc length s and lateral offset d (left positive).
  double SurfaceHeight(double s, double d) const { return BumpHeight(s) + RoughnessHeight(s, d); }
  double ground_z() const { return ground_z_; }
  // World point on the road surface.
  Eigen::Vector3d SurfacePoint(double s, double d) const;

  // Render meshes (RoadMaterial slots, chunks of ~25 m) and centreline samples every 1 m.
  RoadGeometry BuildGeometry() const;
  // Every triangle of BuildGeometry() (same vertices, double precision) for the physics.
  TriangleSoup BuildCollision() const { return CollisionSoup(BuildGeometry()); }
  // The same from a BuildGeometry() result, for a caller that needs both (one build).
  static TriangleSoup CollisionSoup(const RoadGeometry& geometry);

 private:
  struct Wave {
    double ks, kd, phase, amplitude;
  };
  std::vector<double> RowStations() const;
  std::vector<double> CarriagewayColumns() const;
  void BuildChunk(const std::vector<double>& rows, RoadGeometry* geometry) const;
  Mesh BuildGround() const;

  RoadOptions options_;
  RoadPath path_;
  std::vector<Wave> waves_;
  double ground_z_ = -0.15;
};

// RoadOptions from a resolved scenario: shake.scale applied, seed derived, ends sized for speed.
RoadOptions RoadOptionsFromScenario(const Scenario& scenario);

}  // namespace abslam::sim
