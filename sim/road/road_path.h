// The drivable centreline: a natural cubic spline (C2, so curvature is continuous) through the
// route waypoints, parameterised by arc length s in metres. Ground plane (x, y), world frame
// (z up); beyond both ends the path continues straight along the end tangents. A closed path
// is a periodic cubic spline through the waypoints and back to the first (C2 at the join too);
// s then wraps, so s and s + length() are the same point (laps).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace abslam::sim {

class RoadPath {
 public:
  // Waypoints in the frame the path lives in; consecutive points must differ.
  explicit RoadPath(const std::vector<Eigen::Vector2d>& waypoints, bool closed = false);

  double length() const { return s_table_.back(); }  // s runs over [0, length()]
  const std::vector<Eigen::Vector2d>& waypoints() const { return waypoints_; }
  bool closed() const { return closed_; }
  // s on the first lap, [0, length()), for a closed path; s itself for an open one.
  double Wrap(double s) const;

  Eigen::Vector2d Position(double s) const;
  Eigen::Vector2d Tangent(double s) const;     // unit
  Eigen::Vector2d LeftNormal(double s) const;  // unit, tangent rotated +90 deg
  double Curvature(double s) const;            // 1/m, positive turning left
  // Arc length of the point of the path closest to p, searched within +-search_m of s_hint.
  double Project(const Eigen::Vector2d& p, double s_hint, double search_m = 10.0) const;

 private:
  struct Eval {
    Eigen::Vector2d p, d1, d2;
  };
  Eval EvalSpline(double u) const;  // u = chord-length parameter
  double UFromS(double s) const;

  std::vector<Eigen::Vector2d> waypoints_;  // closed: the first waypoint repeated at the end
  bool closed_ = false;
  std::vector<double> knots_;              // cumulative chord length
  std::vector<Eigen::Vector2d> second_;    // spline second derivatives at the knots
  std::vector<double> u_table_, s_table_;  // arc-length table
};

}  // namespace abslam::sim
