// Sim(3) RANSAC with closed-form minimal solutions and its Ceres refinement (sim3_solver.h).
#include "slam/loop/sim3_solver.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "slam/geometry/point_alignment.h"
#include "slam/util/error.h"

namespace abslam::loop {

void Sim3RansacOptions::Check() const {
  Require(probability > 0 && probability < 1, "Sim3 RANSAC: probability must be in (0, 1)");
  Require(min_inliers >= 3, "Sim3 RANSAC: min_inliers must be >= 3");
  Require(max_iterations >= 1, "Sim3 RANSAC: max_iterations must be >= 1");
  Require(chi2 > 0, "Sim3 RANSAC: chi2 must be > 0");
}

void Sim3RefineOptions::Check() const {
  Require(huber_delta > 0 && chi2 > 0, "Sim3 refinement: huber_delta and chi2 must be > 0");
  Require(first_iterations >= 1 && second_iterations >= 0,
          "Sim3 refinement: iterations must be >= 1 and >= 0");
}

namespace {

bool ReprojectsWithin(const PinholeCamera& cam, const Eigen::Vector3d& p, const Eigen::Vector2d& uv,
                      double max_sq) {
  if (p.z() <= 0) return false;
  return (cam.ProjectUnchecked(p) - uv).squaredNorm() < max_sq;
}

}  // namespace

std::vector<bool> Sim3Inliers(const PinholeCamera& cam1, const PinholeCamera& cam2,
                              const std::vector<Sim3Match>& matches, const Sim3d& cam1_from_cam2,
                              double chi2, int* count) {
  const Sim3d cam2_from_cam1 = cam1_from_cam2.Inverse();
  std::vector<bool> inliers(matches.size(), false);
  int n = 0;
  for (size_t i = 0; i < matches.size(); ++i) {
    const Sim3Match& m = matches[i];
    inliers[i] = ReprojectsWithin(cam1, cam1_from_cam2 * m.p_in_cam2, m.uv1, chi2 * m.sigma2_1) &&
                 ReprojectsWithin(cam2, cam2_from_cam1 * m.p_in_cam1, m.uv2, chi2 * m.sigma2_2);
    n += inliers[i];
  }
  if (count) *count = n;
  return inliers;
}

Sim3Estimate SolveSim3Ransac(const PinholeCamera& cam1, const PinholeCamera& cam2,
                             const std::vector<Sim3Match>& matches,
                             const Sim3RansacOptions& options) {
  options.Check();
  Sim3Estimate best;
  const int n = static_cast<int>(matches.size());
  if (n < std::max(3, options.min_inliers)) return best;
  const double w = double(options.min_inliers) / n;
  const double p_fail = 1.0 - w * w * w;
  int iterations = options.max_iterations;
  if (p_fail > 0 && p_fail < 1) {
    iterations = std::min<int>(
        options.max_iterations,
        std::max(1, int(std::ceil(std::log(1.0 - options.probability) / std::log(p_fail)))));
  }
  std::mt19937_64 rng(options.seed);
  std::vector<Eigen::Vector3d> a(3), b(3);
  for (int it = 0; it < iterations; ++it) {
    int idx[3];
    for (int j = 0; j < 3; ++j) {
      bool fresh;
      do {
        idx[j] = static_cast<int>(rng() % static_cast<uint64_t>(n));
        fresh = true;
        for (int k = 0; k < j; ++k) fresh &= idx[k] != idx[j];
      } while (!fresh);
      a[j] = matches[idx[j]].p_in_cam1;
      b[j] = matches[idx[j]].p_in_cam2;
    }
    // Degenerate (collinear or coincident) samples give no rotation.
    if ((a[1] - a[0]).cross(a[2] - a[0]).norm() < 1e-12) continue;
    const Sim3d s = AlignPoints(b, a, AlignScale::kHorn).target_from_source;
    if (!(s.scale > 0) || !std::isfinite(s.scale)) continue;
    int count = 0;
    std::vector<bool> inliers = Sim3Inliers(cam1, cam2, matches, s, options.chi2, &count);
    best.iterations = it + 1;
    if (count > best.num_inliers) {
      best.num_inliers = count;
      best.inliers = std::move(inliers);
      best.cam1_from_cam2 = s;
    }
  }
  if (best.num_inliers >= options.min_inliers) {
    // Refit on all inliers (least squares over the consensus set) and keep it if it holds.
    std::vector<Eigen::Vector3d> ia, ib;
    for (int i = 0; i < n; ++i) {
      if (!best.inliers[i]) continue;
      ia.push_back(matches[i].p_in_cam1);
      ib.push_back(matches[i].p_in_cam2);
    }
    const Sim3d refit = AlignPoints(ib, ia, AlignScale::kHorn).target_from_source;
    int count = 0;
    std::vector<bool> inliers = Sim3Inliers(cam1, cam2, matches, refit, options.chi2, &count);
    if (count >= best.num_inliers) {
      best.cam1_from_cam2 = refit;
      best.inliers = std::move(inliers);
      best.num_inliers = count;
    }
    best.ok = true;
  }
  return best;
}

namespace {

// Sim(3) as a 7-vector x around a fixed start s0: x = [rotation (angle-axis), translation,
// log scale]; cam1_from_cam2 = delta(x) * s0 with delta = (e^x6, R(x0..2), x3..5).
template <typename T>
Eigen::Matrix<T, 3, 1> Map1From2(const T* x, const Sim3d& s0, const Eigen::Vector3d& p2) {
  // p1 = e^x6 R(x) (s0 R0 p2 + t0) + x3..5
  const Eigen::Vector3d q0 = s0 * p2;
  const T q[3] = {T(q0.x()), T(q0.y()), T(q0.z())};
  T rq[3];
  ceres::AngleAxisRotatePoint(x, q, rq);
  const T e = ceres::exp(x[6]);
  return {e * rq[0] + x[3], e * rq[1] + x[4], e * rq[2] + x[5]};
}

template <typename T>
Eigen::Matrix<T, 3, 1> Map2From1(const T* x, const Sim3d& s0, const Eigen::Vector3d& p1) {
  // Inverse of Map1From2: q = R(x)^T (p1 - x3..5) / e^x6, p2 = s0^-1 q.
  const T d[3] = {T(p1.x()) - x[3], T(p1.y()) - x[4], T(p1.z()) - x[5]};
  const T minus[3] = {-x[0], -x[1], -x[2]};
  T q[3];
  ceres::AngleAxisRotatePoint(minus, d, q);
  const T inv_e = ceres::exp(-x[6]);
  const Sim3d s0_inv = s0.Inverse();
  const Eigen::Matrix3d sr = s0_inv.scale * s0_inv.rotation.toRotationMatrix();
  Eigen::Matrix<T, 3, 1> out;
  for (int r = 0; r < 3; ++r) {
    out[r] = T(s0_inv.translation[r]);
    for (int c = 0; c < 3; ++c) out[r] += T(sr(r, c)) * q[c] * inv_e;
  }
  return out;
}

struct Sim3PairCost {
  Sim3PairCost(const PinholeCamera& c1, const PinholeCamera& c2, const Sim3Match& m,
               const Sim3d& s0)
      : cam1(c1), cam2(c2), match(m), start(s0) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p1 = Map1From2(x, start, match.p_in_cam2);
    const Eigen::Matrix<T, 3, 1> p2 = Map2From1(x, start, match.p_in_cam1);
    const T w1 = T(1.0 / std::sqrt(match.sigma2_1)), w2 = T(1.0 / std::sqrt(match.sigma2_2));
    residual[0] = w1 * (T(cam1.fx) * p1[0] / p1[2] + T(cam1.cx) - T(match.uv1.x()));
    residual[1] = w1 * (T(cam1.fy) * p1[1] / p1[2] + T(cam1.cy) - T(match.uv1.y()));
    residual[2] = w2 * (T(cam2.fx) * p2[0] / p2[2] + T(cam2.cx) - T(match.uv2.x()));
    residual[3] = w2 * (T(cam2.fy) * p2[1] / p2[2] + T(cam2.cy) - T(match.uv2.y()));
    return true;
  }
  const PinholeCamera& cam1;
  const PinholeCamera& cam2;
  Sim3Match match;
  Sim3d start;
};

Sim3d Compose(const double* x, const Sim3d& s0) {
  const Eigen::Vector3d w(x[0], x[1], x[2]);
  const double angle = w.norm();
  const Eigen::Quaterniond r = angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle))
                                         : Eigen::Quaterniond::Identity();
  const Sim3d delta(std::exp(x[6]), r, Eigen::Vector3d(x[3], x[4], x[5]));
  return delta * s0;
}

void Solve(const PinholeCamera& cam1, const PinholeCamera& cam2,
           const std::vector<Sim3Match>& matches, const std::vector<bool>& use, const Sim3d& s0,
           double huber, int iterations, double* x) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::HuberLoss loss(huber);
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!use[i]) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Sim3PairCost, 4, 7>(
                                 new Sim3PairCost(cam1, cam2, matches[i], s0)),
                             huber > 0 ? &loss : nullptr, x);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
}

}  // namespace

int RefineSim3(const PinholeCamera& cam1, const PinholeCamera& cam2,
               const std::vector<Sim3Match>& matches, Sim3d* cam1_from_cam2,
               std::vector<bool>* inliers, const Sim3RefineOptions& options) {
  options.Check();
  Require(inliers->size() == matches.size(), "RefineSim3: one inlier flag per match");
  const int start_count = static_cast<int>(std::count(inliers->begin(), inliers->end(), true));
  if (start_count < 10) return 0;
  const Sim3d s0 = *cam1_from_cam2;
  double x[7] = {0, 0, 0, 0, 0, 0, 0};
  Solve(cam1, cam2, matches, *inliers, s0, options.huber_delta, options.first_iterations, x);
  Sim3d s = Compose(x, s0);
  // Drop the pairs above chi2 in either image.
  std::vector<bool> kept = *inliers;
  const Sim3d inv = s.Inverse();
  int count = 0, dropped = 0;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!kept[i]) continue;
    const Sim3Match& m = matches[i];
    const Eigen::Vector3d p1 = s * m.p_in_cam2, p2 = inv * m.p_in_cam1;
    const bool ok =
        p1.z() > 0 && p2.z() > 0 &&
        (cam1.ProjectUnchecked(p1) - m.uv1).squaredNorm() / m.sigma2_1 <= options.chi2 &&
        (cam2.ProjectUnchecked(p2) - m.uv2).squaredNorm() / m.sigma2_2 <= options.chi2;
    kept[i] = ok;
    count += ok;
    dropped += !ok;
  }
  if (count < 10) return 0;
  const int more = dropped > 0 ? options.second_iterations : options.second_iterations / 2;
  if (more > 0) {
    double y[7] = {0, 0, 0, 0, 0, 0, 0};
    Solve(cam1, cam2, matches, kept, s, 0.0, more, y);
    s = Compose(y, s);
  }
  *cam1_from_cam2 = s;
  *inliers = std::move(kept);
  return count;
}

}  // namespace abslam::loop
