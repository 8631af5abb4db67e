// A flat stand-in for sim/road's RoadGeometry, for renderer tests, benchmarks and previews:
// carriageway, raised kerbs/shoulders and ground along a polyline at z = 0 (world z up, metres).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/render/scene_renderer.h"

namespace abslam::sim {

// `route` is a polyline of ground points (x, y); it is resampled every metre.
RoadGeometry MakeSyntheticRoad(const std::vector<Eigen::Vector2d>& route, double width_m = 7.0,
                               int lanes = 2, double shoulder_m = 2.0, double ground_m = 60.0);

}  // namespace abslam::sim
