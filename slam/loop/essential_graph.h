// Pose-graph optimisation over Sim(3) vertices (ORB-SLAM3's essential graph): keyframe poses
// as similarities cam_from_world, edges holding the relative similarity i_from_j measured
// before a loop correction (spanning tree, strong covisibility, earlier loops) or given by the
// loop itself. Ceres, Levenberg-Marquardt, sparse; the optimiser knows nothing of the map.
#pragma once

#include <atomic>
#include <vector>

#include "slam/geometry/rigid3.h"

namespace abslam::loop {

struct EssentialGraph {
  struct Vertex {
    Sim3d cam_from_world;
    bool fixed = false;
  };
  struct Edge {
    int i = 0, j = 0;
    Sim3d i_from_j;  // measured: cam_i_from_world * (cam_j_from_world)^-1
    double weight = 1.0;
  };
  std::vector<Vertex> vertices;
  std::vector<Edge> edges;
};

struct EssentialGraphOptions {
  int max_iterations = 20;
  // Polled between iterations; when it turns true the solve stops and leaves the vertices as
  // they were at the start (no half-corrected graph).
  const std::atomic<bool>* abort = nullptr;
  void Check() const;
};

struct EssentialGraphSummary {
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  bool aborted = false;
};

// The error of one edge as a 7-vector (rotation vector, translation, log scale) of
// i_from_j^-1 * S_i * S_j^-1; zero when the vertices agree with the measurement.
Eigen::Matrix<double, 7, 1> EdgeError(const EssentialGraph& graph, const EssentialGraph::Edge& e);

// Updates graph->vertices in place.
EssentialGraphSummary OptimizeEssentialGraph(EssentialGraph* graph,
                                             const EssentialGraphOptions& options = {});

}  // namespace abslam::loop
