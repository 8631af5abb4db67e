// Helpers for the renderer tests: a standard camera, a straight synthetic road and poses of a
// camera 1.6 m above it looking along +x (world z up).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "sim/render/scene_renderer.h"
#include "sim/render/synthetic_road.h"

namespace abslam::sim::testing {

inline PinholeCamera TestCamera(int w = 640, int h = 480) {
  return PinholeCamera::FromHfov(w, h, 90.0);
}

// Camera optical frame (x right, y down, z forward) looking along world +x from (x, y, height),
// pitched down by pitch_deg.
inline Rigid3d CameraAt(double x, double y = 0.0, double height = 1.6, double pitch_deg = -5.0,
                        double yaw_deg = 0.0) {
  Eigen::Matrix3d world_from_level;
  // columns: cam x (right) = -world y, cam y (down) = -world z, cam z (forward) = +world x
  world_from_level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // pitch about the camera x axis; negative = look down (camera y down -> rotate z towards +y).
  const Eigen::Matrix3d pitch =
      Eigen::AngleAxisd(-pitch_deg * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Rigid3d(Eigen::Matrix3d(yaw * world_from_level * pitch), Eigen::Vector3d(x, y, height));
}

// One exposure's sub-frame poses: `subframes` cameras 1 cm apart from x along the road.
inline std::vector<Rigid3d> Exposure(double x, int subframes) {
  std::vector<Rigid3d> poses;
  for (int k = 0; k < subframes; ++k) poses.push_back(CameraAt(x + 0.01 * k));
  return poses;
}

inline RoadGeometry StraightRoad(double length_m = 400.0) {
  return MakeSyntheticRoad({{-50.0, 0.0}, {length_m, 0.0}});
}

inline RendererOptions Options(const std::string& scene = "none") {
  RendererOptions o;
  o.camera = TestCamera();
  o.scenes_root = ABSLAM_SOURCE_DIR "/scenes";
  o.scene = scene;
  return o;
}

}  // namespace abslam::sim::testing
