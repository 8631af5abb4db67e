// Natural cubic spline in chord-length parameter u, then an arc-length table s(u) sampled
// every 2 cm; s -> u by interpolation in that table.
#include "sim/road/road_path.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "slam/util/error.h"

namespace abslam::sim {

RoadPath::RoadPath(const std::vector<Eigen::Vector2d>& waypoints_in, bool closed)
    : waypoints_(waypoints_in), closed_(closed) {
  Require(waypoints_in.size() >= (closed ? 3u : 2u),
          closed ? "road.route: expected at least 3 waypoints for a closed route"
                 : "road.route: expected at least 2 waypoints");
  if (closed) waypoints_.push_back(waypoints_in.front());
  const std::vector<Eigen::Vector2d>& waypoints = waypoints_;
  const size_t n = waypoints.size();
  knots_.assign(n, 0.0);
  for (size_t i = 1; i < n; ++i) {
    const double h = (waypoints[i] - waypoints[i - 1]).norm();
    Require(h > 1e-6, "road.route[" + std::to_string(i) +
                          "]: expected a waypoint distinct from the previous one");
    knots_[i] = knots_[i - 1] + h;
  }
  // Natural spline: M_0 = M_{n-1} = 0, tridiagonal system for the interior second derivatives.
  second_.assign(n, Eigen::Vector2d::Zero());
  if (closed) {
    // Periodic spline: M_0 = M_{n-1}; one cyclic equation per distinct waypoint (m of them).
    const size_t m = n - 1;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
    Eigen::MatrixXd r(m, 2);
    for (size_t i = 0; i < m; ++i) {
      const size_t prev = (i + m - 1) % m, next = (i + 1) % m;
      const double h0 = i == 0 ? knots_[n - 1] - knots_[n - 2] : knots_[i] - knots_[i - 1];
      const double h1 = knots_[i + 1] - knots_[i];
      a(i, prev) += h0;
      a(i, i) += 2.0 * (h0 + h1);
      a(i, next) += h1;
      const Eigen::Vector2d rhs =
          6.0 * ((waypoints[i + 1] - waypoints[i]) / h1 - (waypoints[i] - waypoints[prev]) / h0);
      r.row(i) = rhs.transpose();
    }
    const Eigen::MatrixXd x = a.partialPivLu().solve(r);
    for (size_t i = 0; i < m; ++i) second_[i] = x.row(i).transpose();
    second_[m] = second_[0];
  } else if (n > 2) {
    const size_t m = n - 2;
    std::vector<double> a(m), b(m), c(m);
    std::vector<Eigen::Vector2d> r(m);
    for (size_t k = 0; k < m; ++k) {
      const size_t i = k + 1;
      const double h0 = knots_[i] - knots_[i - 1], h1 = knots_[i + 1] - knots_[i];
      a[k] = h0;
      b[k] = 2.0 * (h0 + h1);
      c[k] = h1;
      r[k] =
          6.0 * ((waypoints[i + 1] - waypoints[i]) / h1 - (waypoints[i] - waypoints[i - 1]) / h0);
    }
    for (size_t k = 1; k < m; ++k) {  // Thomas algorithm
      const double w = a[k] / b[k - 1];
      b[k] -= w * c[k - 1];
      r[k] -= w * r[k - 1];
    }
    std::vector<Eigen::Vector2d> x(m);
    x[m - 1] = r[m - 1] / b[m - 1];
    for (size_t k = m - 1; k-- > 0;) x[k] = (r[k] - c[k] * x[k + 1]) / b[k];
    for (size_t k = 0; k < m; ++k) second_[k + 1] = x[k];
  }
  // Arc-length table.
  const double u_end = knots_.back();
  const int steps = std::max(2, int(std::ceil(u_end / 0.02)));
  u_table_.resize(steps + 1);
  s_table_.resize(steps + 1);
  u_table_[0] = 0.0;
  s_table_[0] = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double u = u_end * k / steps;
    // Midpoint speed rule: exact to O(du^3) per step.
    const double speed = EvalSpline(u - 0.5 * u_end / steps).d1.norm();
    u_table_[k] = u;
    s_table_[k] = s_table_[k - 1] + speed * (u_end / steps);
  }
}

RoadPath::Eval RoadPath::EvalSpline(double u) const {
  const size_t n = knots_.size();
  size_t i = size_t(std::upper_bound(knots_.begin(), knots_.end(), u) - knots_.begin());
  i = std::clamp<size_t>(i, 1, n - 1);
  const double u0 = knots_[i - 1], u1 = knots_[i], h = u1 - u0;
  const double A = (u1 - u) / h, B = (u - u0) / h;
  const Eigen::Vector2d &p0 = waypoints_[i - 1], &p1 = waypoints_[i];
  const Eigen::Vector2d &m0 = second_[i - 1], &m1 = second_[i];
  Eval e;
  e.p = A * p0 + B * p1 + ((A * A * A - A) * m0 + (B * B * B - B) * m1) * (h * h / 6.0);
  e.d1 = (p1 - p0) / h + (-(3 * A * A - 1) * m0 + (3 * B * B - 1) * m1) * (h / 6.0);
  e.d2 = A * m0 + B * m1;
  return e;
}

double RoadPath::UFromS(double s) const {
  s = std::clamp(s, 0.0, length());
  size_t k = size_t(std::upper_bound(s_table_.begin(), s_table_.end(), s) - s_table_.begin());
  k = std::clamp<size_t>(k, 1, s_table_.size() - 1);
  const double f = (s - s_table_[k - 1]) / (s_table_[k] - s_table_[k - 1]);
  return u_table_[k - 1] + f * (u_table_[k] - u_table_[k - 1]);
}

double RoadPath::Wrap(double s) const {
  if (!closed_) return s;
  const double l = length();
  const double w = s - l * std::floor(s / l);
  return w >= l ? 0.0 : w;
}

Eigen::Vector2d RoadPath::Position(double s) const {
  s = Wrap(s);
  if (s < 0.0) return waypoints_.front() + s * Tangent(0.0);
  if (s > length()) return EvalSpline(knots_.back()).p + (s - length()) * Tangent(length());
  return EvalSpline(UFromS(s)).p;
}

Eigen::Vector2d RoadPath::Tangent(double s) const {
  return EvalSpline(UFromS(Wrap(s))).d1.normalized();
}

Eigen::Vector2d RoadPath::LeftNormal(double s) const {
  const Eigen::Vector2d t = Tangent(s);
  return {-t.y(), t.x()};
}

double RoadPath::Curvature(double s) const {
  s = Wrap(s);
  if (s < 0.0 || s > length()) return 0.0;
  const Eval e = EvalSpline(UFromS(s));
  const double speed = e.d1.norm();
  return (e.d1.x() * e.d2.y() - e.d1.y() * e.d2.x()) / (speed * speed * speed);
}

double RoadPath::Project(const Eigen::Vector2d& p, double s_hint, double search_m) const {
  // Coarse scan at 0.25 m, then a few Newton steps on (p - c(s)) . t(s) = 0.
  double best_s = s_hint, best_d2 = 1e300;
  for (double s = s_hint - search_m; s <= s_hint + search_m; s += 0.25) {
    const double d2 = (Position(s) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s;
    }
  }
  double s = best_s;
  for (int it = 0; it < 4; ++it) {
    const Eigen::Vector2d t = Tangent(s);
    const double step = (p - Position(s)).dot(t);
    s += std::clamp(step, -0.3, 0.3);
  }
  return s;
}

}  // namespace abslam::sim
