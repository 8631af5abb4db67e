// Building blocks of two-view geometry (docs/tracking.md): point normalisation,
// homography by DLT, fundamental matrix by the 8-point method, their ORB-SLAM scores, and the
// decompositions of E and H. Pixels are undistorted; H21 and F21 map image 1 to image 2.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace abslam {

// Translates by the mean and scales each axis by 1 / (mean absolute deviation).
// normalized[i] = T * (points[i], 1).
struct NormalizedPoints {
  std::vector<Eigen::Vector2d> points;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
};
NormalizedPoints NormalizePoints(const std::vector<Eigen::Vector2d>& points);

// H21 with x2 ~ H21 x1 from >= 4 correspondences (DLT, smallest right singular vector).
Eigen::Matrix3d ComputeHomographyDlt(const std::vector<Eigen::Vector2d>& p1,
                                     const std::vector<Eigen::Vector2d>& p2);

// F21 with x2^T F21 x1 = 0 from >= 8 correspondences, rank 2 enforced by SVD.
Eigen::Matrix3d ComputeFundamental8Point(const std::vector<Eigen::Vector2d>& p1,
                                         const std::vector<Eigen::Vector2d>& p2);

// Symmetric transfer score: per side, chi2 = d^2 / sigma^2; a side with chi2 <= 5.991 adds
// 5.991 - chi2; a match is an inlier when both sides pass.
double ScoreHomography(const Eigen::Matrix3d& H21, const Eigen::Matrix3d& H12,
                       const std::vector<Eigen::Vector2d>& uv1,
                       const std::vector<Eigen::Vector2d>& uv2, double sigma,
                       std::vector<bool>* inliers);

// Point-to-epipolar-line score: per side, chi2 = d^2 / sigma^2; a side with chi2 <= 3.841 adds
// 5.991 - chi2; a match is an inlier when both sides pass.
double ScoreFundamental(const Eigen::Matrix3d& F21, const std::vector<Eigen::Vector2d>& uv1,
                        const std::vector<Eigen::Vector2d>& uv2, double sigma,
                        std::vector<bool>* inliers);

// E = U diag(1,1,0) V^T -> rotations R1 = U W V^T, R2 = U W^T V^T (det +1) and t = U.col(2), |t|
// = 1. The four hypotheses are (R1, t), (R2, t), (R1, -t), (R2, -t) (cam2_from_cam1).
void DecomposeEssential(const Eigen::Matrix3d& E, Eigen::Matrix3d* R1, Eigen::Matrix3d* R2,
                        Eigen::Vector3d* t);

// Faugeras' decomposition of the calibrated homography A = K^-1 H21 K into up to 8 motion
// hypotheses (R, t with |t| = 1, plane normal n). Returns false when the singular values are too
// close (ratio < 1.00001), i.e. the decomposition is ill-defined.
struct HomographyMotion {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  Eigen::Vector3d n;
};
bool DecomposeHomography(const Eigen::Matrix3d& H21, const Eigen::Matrix3d& K,
                         std::vector<HomographyMotion>* motions);

}  // namespace abslam
