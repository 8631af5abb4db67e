// PnP RANSAC with our own seeded sampling around OpenCV's minimal AP3P solver, then a
// Gauss-Newton refinement of the reprojection error on the inliers; linear triangulation.
#include "slam/solve/pnp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <random>

#include "slam/util/error.h"

namespace abslam {

void PnpRansacOptions::Check() const {
  Require(reprojection_threshold_px > 0, "PnpRansacOptions.reprojection_threshold_px must be > 0");
  Require(max_iterations > 0, "PnpRansacOptions.max_iterations must be > 0");
  Require(confidence > 0 && confidence < 1, "PnpRansacOptions.confidence must be in (0, 1)");
  Require(min_inliers >= 4, "PnpRansacOptions.min_inliers must be >= 4");
}

namespace {

Eigen::Quaterniond ExpSo3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12)
    return Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
}

// Squared reprojection error, or +inf behind the camera.
double SquaredError(const Eigen::Matrix3d& K, const Rigid3d& cam_from_world,
                    const Eigen::Vector3d& p_in_world, const Eigen::Vector2d& uv) {
  const Eigen::Vector3d p = cam_from_world * p_in_world;
  if (!(p.z() > 0)) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d proj(K(0, 0) * p.x() / p.z() + K(0, 2), K(1, 1) * p.y() / p.z() + K(1, 2));
  return (proj - uv).squaredNorm();
}

struct Consensus {
  std::vector<int> inliers;
  double cost = 0.0;  // truncated squared error (MSAC), tie breaker
};

Consensus Evaluate(const Eigen::Matrix3d& K, const Rigid3d& pose,
                   const std::vector<Eigen::Vector3d>& pw, const std::vector<Eigen::Vector2d>& uv,
                   double th2) {
  Consensus c;
  for (size_t i = 0; i < pw.size(); ++i) {
    const double e2 = SquaredError(K, pose, pw[i], uv[i]);
    if (e2 <= th2) {
      c.inliers.push_back(static_cast<int>(i));
      c.cost += e2;
    } else {
      c.cost += th2;
    }
  }
  return c;
}

// Gauss-Newton on sum of squared reprojection errors with a left perturbation of cam_from_world.
Rigid3d RefinePose(const Eigen::Matrix3d& K, Rigid3d pose, const std::vector<Eigen::Vector3d>& pw,
                   const std::vector<Eigen::Vector2d>& uv, const std::vector<int>& subset,
                   int iterations) {
  const double fx = K(0, 0), fy = K(1, 1), cx = K(0, 2), cy = K(1, 2);
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i : subset) {
      const Eigen::Vector3d p = pose * pw[i];
      if (!(p.z() > 0)) continue;
      const double iz = 1.0 / p.z();
      const Eigen::Vector2d r(fx * p.x() * iz + cx - uv[i].x(), fy * p.y() * iz + cy - uv[i].y());
      Eigen::Matrix<double, 2, 3> Jp;
      Jp << fx * iz, 0, -fx * p.x() * iz * iz, 0, fy * iz, -fy * p.y() * iz * iz;
      Eigen::Matrix<double, 2, 6> J;
      J.leftCols<3>() = Jp;              // d/d translation delta
      J.rightCols<3>() = -Jp * Skew(p);  // d/d rotation delta (left)
      H += J.transpose() * J;
      b += J.transpose() * r;
    }
    const Eigen::Matrix<double, 6, 1> delta = H.ldlt().solve(-b);
    if (!delta.allFinite()) break;
    const Eigen::Quaterniond dq = ExpSo3(delta.tail<3>());
    pose = Rigid3d(dq * pose.rotation, dq * pose.translation + delta.head<3>());
    if (delta.norm() < 1e-10) break;
  }
  return pose;
}

}  // namespace

std::optional<PnpResult> SolvePnpRansac(const Eigen::Matrix3d& K,
                                        const std::vector<Eigen::Vector3d>& p_in_world,
                                        const std::vector<Eigen::Vector2d>& uv,
                                        const PnpRansacOptions& options) {
  options.Check();
  Require(p_in_world.size() == uv.size(), "SolvePnpRansac: p_in_world and uv differ in size");
  const int n = static_cast<int>(uv.size());
  if (n < std::max(4, options.min_inliers)) return std::nullopt;
  const double th2 = options.reprojection_threshold_px * options.reprojection_threshold_px;
  cv::Mat K_cv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K_cv.at<double>(r, c) = K(r, c);

  std::mt19937_64 rng(options.seed);
  Consensus best;
  Rigid3d best_pose;
  bool have_best = false;
  int needed = options.max_iterations;
  std::vector<cv::Point3d> obj(3);
  std::vector<cv::Point2d> img(3);
  for (int it = 0; it < needed && it < options.max_iterations; ++it) {
    int idx[3];
    for (int j = 0; j < 3; ++j) {
      bool fresh = false;
      while (!fresh) {
        idx[j] = static_cast<int>(rng() % static_cast<uint64_t>(n));
        fresh = true;
        for (int k = 0; k < j; ++k) fresh = fresh && idx[k] != idx[j];
      }
      obj[j] = cv::Point3d(p_in_world[idx[j]].x(), p_in_world[idx[j]].y(), p_in_world[idx[j]].z());
      img[j] = cv::Point2d(uv[idx[j]].x(), uv[idx[j]].y());
    }
    std::vector<cv::Mat> rvecs, tvecs;
    int num_solutions = 0;
    try {
      num_solutions = cv::solveP3P(obj, img, K_cv, cv::noArray(), rvecs, tvecs, cv::SOLVEPNP_AP3P);
    } catch (const cv::Exception&) {
      continue;  // degenerate minimal sample
    }
    for (int s = 0; s < num_solutions; ++s) {
      cv::Mat R_cv;
      cv::Rodrigues(rvecs[s], R_cv);
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = R_cv.at<double>(r, c);
      const Eigen::Vector3d t(tvecs[s].at<double>(0), tvecs[s].at<double>(1),
                              tvecs[s].at<double>(2));
      if (!R.allFinite() || !t.allFinite()) continue;
      const Rigid3d pose(R, t);
      Consensus c = Evaluate(K, pose, p_in_world, uv, th2);
      if (!have_best || c.inliers.size() > best.inliers.size() ||
          (c.inliers.size() == best.inliers.size() && c.cost < best.cost)) {
        best = std::move(c);
        best_pose = pose;
        have_best = true;
        // Adaptive number of iterations for the requested confidence.
        const double w = static_cast<double>(best.inliers.size()) / n;
        const double p_fail = 1.0 - w * w * w;
        if (p_fail <= 0) {
          needed = it + 1;
        } else {
          const double k = std::log(1.0 - options.confidence) / std::log(p_fail);
          if (std::isfinite(k))
            needed = std::min(options.max_iterations, static_cast<int>(std::ceil(k)));
        }
      }
    }
  }
  if (!have_best || static_cast<int>(best.inliers.size()) < std::max(options.min_inliers, 4))
    return std::nullopt;

  // Refine on the inliers, re-select inliers at the refined pose, refine once more.
  Rigid3d pose = RefinePose(K, best_pose, p_in_world, uv, best.inliers, 10);
  Consensus c = Evaluate(K, pose, p_in_world, uv, th2);
  if (static_cast<int>(c.inliers.size()) < options.min_inliers) return std::nullopt;
  pose = RefinePose(K, pose, p_in_world, uv, c.inliers, 10);
  c = Evaluate(K, pose, p_in_world, uv, th2);
  if (static_cast<int>(c.inliers.size()) < options.min_inliers) return std::nullopt;
  return PnpResult{pose, std::move(c.inliers)};
}

}  // namespace abslam
