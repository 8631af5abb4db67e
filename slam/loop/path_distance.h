// The keyframe path between two keyframes once loops have closed, for the loop stage's drift
// bound (docs/loop-closing.md). Each keyframe has a position on the path the camera travelled
// (the running sum of keyframe steps); a closed loop or a merge seam links two positions at no
// cost, since its correction removed the drift between them. Drift between two keyframes then
// grows with the shortest walk along the path that may take those links, not with the path
// travelled since the older one.
#pragma once

#include <utility>
#include <vector>

namespace abslam::loop {

// Shortest distance from position a to position b along a one-dimensional path, moving freely
// along it (cost |x - y|) and crossing each link (p, q) at no cost.
double PathDistance(double a, double b, const std::vector<std::pair<double, double>>& links);

}  // namespace abslam::loop
