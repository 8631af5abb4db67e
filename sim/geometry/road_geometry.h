// The road's render geometry: meshes by material slot and centreline samples for placing
// objects beside the road. Built by sim/road (Road::BuildGeometry), drawn by sim/render
// (SceneRenderer), driven on by sim/physics (through Road::CollisionSoup). World frame: z up,
// metres.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/geometry/mesh.h"

namespace abslam::sim {

// A sample of the road centreline, for placing objects beside the road.
struct CenterlineSample {
  double s_m = 0.0;          // distance along the route
  Eigen::Vector3d position;  // on the road surface, world
  Eigen::Vector3d tangent;   // unit, horizontal, direction of travel
};

// Material slots the road meshes use:
//   kRoadSurface: carriageway, uv.x in [0,1] from the left edge to the right edge, uv.y = s in
//   metres; kShoulder: kerbs and shoulders, uv in metres; kGround: surrounding terrain, uv in
//   metres.
enum RoadMaterial : int { kRoadSurface = 0, kShoulder = 1, kGround = 2, kNumRoadMaterials = 3 };

struct RoadGeometry {
  std::vector<Mesh> meshes;                  // Mesh::material is one of RoadMaterial
  std::vector<CenterlineSample> centerline;  // spacing <= 1 m
  double road_width_m = 7.0;
  int lanes = 2;
  // Contrast of the asphalt texture's fine grain and speckles: 1 the default texture, 0 smooth.
  double surface_grain = 1.0;
};

}  // namespace abslam::sim
