// Essential-graph optimisation over Sim(3) vertices with Ceres (essential_graph.h).
#include "slam/loop/essential_graph.h"

#include <ceres/ceres.h>

#include <cmath>

#include "slam/util/error.h"

namespace abslam::loop {

void EssentialGraphOptions::Check() const {
  Require(max_iterations >= 1, "essential graph: max_iterations must be >= 1");
}

namespace {

// Residual of an edge from the parameter blocks of its two vertices: quaternion (x, y, z, w),
// translation, log scale for each.
struct Sim3EdgeCost {
  Sim3EdgeCost(const Sim3d& measured, double weight)
      : inv(measured.Inverse()), sqrt_weight(std::sqrt(weight)) {}

  template <typename T>
  bool operator()(const T* qi, const T* ti, const T* li, const T* qj, const T* tj, const T* lj,
                  T* r) const {
    using Q = Eigen::Quaternion<T>;
    using V = Eigen::Matrix<T, 3, 1>;
    const Q q_i(qi[3], qi[0], qi[1], qi[2]), q_j(qj[3], qj[0], qj[1], qj[2]);
    const V t_i(ti[0], ti[1], ti[2]), t_j(tj[0], tj[1], tj[2]);
    const T s_i = ceres::exp(li[0]), s_j = ceres::exp(lj[0]);
    // X = S_i * S_j^-1.
    const Q qj_inv = q_j.conjugate();
    const Q x_q = q_i * qj_inv;
    const V x_t = t_i - (s_i / s_j) * (q_i * (qj_inv * t_j));
    // E = measured^-1 * X.
    const Q m_q(T(inv.rotation.w()), T(inv.rotation.x()), T(inv.rotation.y()), T(inv.rotation.z()));
    const V m_t = inv.translation.cast<T>();
    Q e_q = m_q * x_q;
    const V e_t = T(inv.scale) * (m_q * x_t) + m_t;
    const T e_ls = li[0] - lj[0] + T(std::log(inv.scale));
    if (e_q.w() < T(0)) e_q.coeffs() = -e_q.coeffs();
    const T w = T(sqrt_weight);
    r[0] = w * T(2) * e_q.x();
    r[1] = w * T(2) * e_q.y();
    r[2] = w * T(2) * e_q.z();
    r[3] = w * e_t[0];
    r[4] = w * e_t[1];
    r[5] = w * e_t[2];
    r[6] = w * e_ls;
    return true;
  }

  Sim3d inv;
  double sqrt_weight;
};

class AbortCallback : public ceres::IterationCallback {
 public:
  explicit AbortCallback(const std::atomic<bool>* flag) : flag_(flag) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return flag_ && flag_->load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* flag_;
};

}  // namespace

Eigen::Matrix<double, 7, 1> EdgeError(const EssentialGraph& graph, const EssentialGraph::Edge& e) {
  const Sim3d& si = graph.vertices[e.i].cam_from_world;
  const Sim3d& sj = graph.vertices[e.j].cam_from_world;
  const Sim3d err = e.i_from_j.Inverse() * si * sj.Inverse();
  const Eigen::AngleAxisd aa(err.rotation);
  Eigen::Matrix<double, 7, 1> out;
  out.head<3>() = aa.angle() * aa.axis();
  out.segment<3>(3) = err.translation;
  out[6] = std::log(err.scale);
  return out;
}

EssentialGraphSummary OptimizeEssentialGraph(EssentialGraph* graph,
                                             const EssentialGraphOptions& options) {
  options.Check();
  EssentialGraphSummary summary;
  const size_t n = graph->vertices.size();
  for (const auto& e : graph->edges) {
    Require(e.i >= 0 && e.j >= 0 && size_t(e.i) < n && size_t(e.j) < n && e.i != e.j,
            "essential graph: edge with a bad vertex index");
    Require(e.weight > 0 && e.i_from_j.scale > 0, "essential graph: edge weight and scale > 0");
  }
  if (graph->edges.empty()) return summary;
  std::vector<std::array<double, 4>> q(n);
  std::vector<std::array<double, 3>> t(n);
  std::vector<double> ls(n);
  for (size_t v = 0; v < n; ++v) {
    const Sim3d& s = graph->vertices[v].cam_from_world;
    Require(s.scale > 0, "essential graph: vertex scale must be > 0");
    const Eigen::Quaterniond r = s.rotation.normalized();
    q[v] = {r.x(), r.y(), r.z(), r.w()};
    t[v] = {s.translation.x(), s.translation.y(), s.translation.z()};
    ls[v] = std::log(s.scale);
  }
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::EigenQuaternionManifold quaternion;
  for (const auto& e : graph->edges) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Sim3EdgeCost, 7, 4, 3, 1, 4, 3, 1>(
                                 new Sim3EdgeCost(e.i_from_j, e.weight)),
                             nullptr, q[e.i].data(), t[e.i].data(), &ls[e.i], q[e.j].data(),
                             t[e.j].data(), &ls[e.j]);
  }
  bool any_fixed = false;
  for (size_t v = 0; v < n; ++v) {
    if (!problem.HasParameterBlock(q[v].data())) continue;
    problem.SetManifold(q[v].data(), &quaternion);
    if (graph->vertices[v].fixed) {
      any_fixed = true;
      problem.SetParameterBlockConstant(q[v].data());
      problem.SetParameterBlockConstant(t[v].data());
      problem.SetParameterBlockConstant(&ls[v]);
    }
  }
  Require(any_fixed, "essential graph: at least one vertex must be fixed (the gauge)");
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  AbortCallback abort(options.abort);
  if (options.abort) so.callbacks.push_back(&abort);
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);
  summary.iterations = static_cast<int>(s.iterations.size());
  summary.initial_cost = s.initial_cost;
  summary.final_cost = s.final_cost;
  summary.aborted = s.termination_type == ceres::USER_FAILURE;
  if (summary.aborted) return summary;  // vertices untouched
  for (size_t v = 0; v < n; ++v) {
    Sim3d& out = graph->vertices[v].cam_from_world;
    out = Sim3d(std::exp(ls[v]), Eigen::Quaterniond(q[v][3], q[v][0], q[v][1], q[v][2]),
                Eigen::Vector3d(t[v][0], t[v][1], t[v][2]));
  }
  return summary;
}

}  // namespace abslam::loop
