#include "slam/feature/quadtree.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace abslam {

namespace {

struct Node {
  float x0, y0, x1, y1;  // half-open [x0, x1) x [y0, y1), except at the region's far edges
  std::vector<int> members;
};

// Splitting stops at one keypoint or at a cell of about a pixel (FAST never repeats a pixel).
bool Splittable(const Node& node) {
  return node.members.size() > 1 && (node.x1 - node.x0 > 1.0f || node.y1 - node.y0 > 1.0f);
}

// Appends the non-empty quarters of `node` to `out` (in a fixed order).
void Split(const Node& node, const std::vector<cv::KeyPoint>& keypoints, std::vector<Node>* out) {
  const float half_x = node.x0 + std::ceil((node.x1 - node.x0) / 2.0f);
  const float half_y = node.y0 + std::ceil((node.y1 - node.y0) / 2.0f);
  Node children[4] = {{node.x0, node.y0, half_x, half_y, {}},
                      {half_x, node.y0, node.x1, half_y, {}},
                      {node.x0, half_y, half_x, node.y1, {}},
                      {half_x, half_y, node.x1, node.y1, {}}};
  for (Node& c : children) c.members.reserve(node.members.size() / 2 + 1);
  for (int i : node.members) {
    const cv::Point2f& p = keypoints[i].pt;
    const int quarter = (p.x < half_x ? 0 : 1) + (p.y < half_y ? 0 : 2);
    children[quarter].members.push_back(i);
  }
  for (Node& c : children) {
    if (!c.members.empty()) out->push_back(std::move(c));
  }
}

// Final phase: split the most populated nodes first until the target is reached.
void SplitLargestFirst(const std::vector<cv::KeyPoint>& keypoints, size_t n_target,
                       std::vector<Node>* nodes) {
  while (nodes->size() < n_target) {
    std::vector<int> order;
    for (size_t i = 0; i < nodes->size(); ++i) {
      if (Splittable((*nodes)[i])) order.push_back(static_cast<int>(i));
    }
    if (order.empty()) return;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return (*nodes)[a].members.size() > (*nodes)[b].members.size();
    });
    for (int i : order) {
      std::vector<Node> children;
      Split((*nodes)[i], keypoints, &children);
      (*nodes)[i] = std::move(children[0]);
      for (size_t c = 1; c < children.size(); ++c) nodes->push_back(std::move(children[c]));
      if (nodes->size() >= n_target) return;
    }
  }
}

}  // namespace

std::vector<cv::KeyPoint> DistributeQuadtree(const std::vector<cv::KeyPoint>& keypoints,
                                             float min_x, float max_x, float min_y, float max_y,
                                             int n_target) {
  if (keypoints.empty() || n_target <= 0) return {};
  const float width = max_x - min_x;
  const float height = std::max(1.0f, max_y - min_y);
  const int n_roots = std::max(1, static_cast<int>(std::lround(width / height)));
  const float root_width = width / n_roots;

  std::vector<Node> nodes(n_roots);
  for (int r = 0; r < n_roots; ++r) {
    nodes[r] = {min_x + r * root_width, min_y, min_x + (r + 1) * root_width, max_y + 1.0f, {}};
  }
  nodes.back().x1 = max_x + 1.0f;
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const int r =
        std::clamp(static_cast<int>((keypoints[i].pt.x - min_x) / root_width), 0, n_roots - 1);
    nodes[r].members.push_back(static_cast<int>(i));
  }
  nodes.erase(
      std::remove_if(nodes.begin(), nodes.end(), [](const Node& n) { return n.members.empty(); }),
      nodes.end());

  const size_t target = static_cast<size_t>(n_target);
  while (nodes.size() < target) {
    std::vector<Node> next;
    next.reserve(nodes.size() * 4);
    int n_split = 0;
    for (Node& node : nodes) {
      if (Splittable(node)) {
        Split(node, keypoints, &next);
        ++n_split;
      } else {
        next.push_back(std::move(node));
      }
    }
    nodes = std::move(next);
    if (n_split == 0 || nodes.size() >= target) break;
    const size_t n_splittable = static_cast<size_t>(
        std::count_if(nodes.begin(), nodes.end(), [](const Node& n) { return Splittable(n); }));
    // A full round would overshoot: finish with the most populated nodes first.
    if (nodes.size() + 3 * n_splittable > target) {
      SplitLargestFirst(keypoints, target, &nodes);
      break;
    }
  }

  std::vector<cv::KeyPoint> kept;
  kept.reserve(nodes.size());
  for (const Node& node : nodes) {
    int best = node.members[0];
    for (int i : node.members) {
      if (keypoints[i].response > keypoints[best].response) best = i;
    }
    kept.push_back(keypoints[best]);
  }
  return kept;
}

}  // namespace abslam
