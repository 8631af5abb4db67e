#include "slam/loop/path_distance.h"

#include <cmath>
#include <limits>

namespace abslam::loop {

double PathDistance(double a, double b, const std::vector<std::pair<double, double>>& links) {
  // Dijkstra over a, b and the links' ends: any two nodes are |x - y| apart along the path, the
  // two ends of a link 0. The loop stage holds a few links, so the dense form is cheap.
  std::vector<double> pos{a, b};
  for (const auto& [p, q] : links) {
    pos.push_back(p);
    pos.push_back(q);
  }
  const size_t n = pos.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<bool> done(n, false);
  dist[0] = 0.0;
  for (size_t iter = 0; iter < n; ++iter) {
    size_t u = n;
    for (size_t i = 0; i < n; ++i) {
      if (!done[i] && (u == n || dist[i] < dist[u])) u = i;
    }
    if (u == n || u == 1) break;
    done[u] = true;
    for (size_t v = 0; v < n; ++v) {
      if (done[v]) continue;
      // Nodes 2k and 2k + 1 are the ends of link k.
      const bool linked = u >= 2 && v >= 2 && (u - 2) / 2 == (v - 2) / 2;
      const double w = linked ? 0.0 : std::abs(pos[u] - pos[v]);
      if (dist[u] + w < dist[v]) dist[v] = dist[u] + w;
    }
  }
  return dist[1];
}

}  // namespace abslam::loop
