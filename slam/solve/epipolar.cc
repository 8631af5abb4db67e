#include "slam/solve/epipolar.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <utility>
#include <vector>

namespace abslam {

NormalizedPoints NormalizePoints(const std::vector<Eigen::Vector2d>& points) {
  NormalizedPoints out;
  const size_t n = points.size();
  out.points.resize(n);
  if (n == 0) return out;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(n);
  Eigen::Vector2d dev = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    out.points[i] = points[i] - mean;
    dev += out.points[i].cwiseAbs();
  }
  dev /= static_cast<double>(n);
  const double sx = dev.x() > 0 ? 1.0 / dev.x() : 1.0;
  const double sy = dev.y() > 0 ? 1.0 / dev.y() : 1.0;
  for (auto& p : out.points) p = Eigen::Vector2d(p.x() * sx, p.y() * sy);
  out.T << sx, 0, -mean.x() * sx, 0, sy, -mean.y() * sy, 0, 0, 1;
  return out;
}

namespace {

// Smallest right singular vector of A, reshaped row-major into 3x3. Fixed-size A for the
// minimal RANSAC sets (8 points), dynamic for the least-squares re-fits.
template <typename MatrixA>
Eigen::Matrix3d NullVector3x3(const MatrixA& A) {
  Eigen::JacobiSVD<MatrixA> svd(A, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Eigen::Matrix3d M;
  M << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  return M;
}

template <typename MatrixA>
void FillHomographyRows(const std::vector<Eigen::Vector2d>& p1,
                        const std::vector<Eigen::Vector2d>& p2, MatrixA* A) {
  for (int i = 0; i < static_cast<int>(p1.size()); ++i) {
    const double u1 = p1[i].x(), v1 = p1[i].y(), u2 = p2[i].x(), v2 = p2[i].y();
    A->row(2 * i) << 0, 0, 0, -u1, -v1, -1, v2 * u1, v2 * v1, v2;
    A->row(2 * i + 1) << u1, v1, 1, 0, 0, 0, -u2 * u1, -u2 * v1, -u2;
  }
}

template <typename MatrixA>
void FillFundamentalRows(const std::vector<Eigen::Vector2d>& p1,
                         const std::vector<Eigen::Vector2d>& p2, MatrixA* A) {
  for (int i = 0; i < static_cast<int>(p1.size()); ++i) {
    const double u1 = p1[i].x(), v1 = p1[i].y(), u2 = p2[i].x(), v2 = p2[i].y();
    A->row(i) << u2 * u1, u2 * v1, u2, v2 * u1, v2 * v1, v2, u1, v1, 1;
  }
}

}  // namespace

Eigen::Matrix3d ComputeHomographyDlt(const std::vector<Eigen::Vector2d>& p1,
                                     const std::vector<Eigen::Vector2d>& p2) {
  const int n = static_cast<int>(p1.size());
  if (n == 8) {
    Eigen::Matrix<double, 16, 9> A;
    FillHomographyRows(p1, p2, &A);
    return NullVector3x3(A);
  }
  // Full V so that the null vector exists also for the minimal 8-row (4-point) system.
  Eigen::MatrixXd A(2 * n, 9);
  FillHomographyRows(p1, p2, &A);
  return NullVector3x3(A);
}

Eigen::Matrix3d ComputeFundamental8Point(const std::vector<Eigen::Vector2d>& p1,
                                         const std::vector<Eigen::Vector2d>& p2) {
  const int n = static_cast<int>(p1.size());
  Eigen::Matrix3d F_pre;
  if (n == 8) {
    Eigen::Matrix<double, 8, 9> A;
    FillFundamentalRows(p1, p2, &A);
    F_pre = NullVector3x3(A);
  } else {
    Eigen::MatrixXd A(n, 9);
    FillFundamentalRows(p1, p2, &A);
    F_pre = NullVector3x3(A);
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd2(F_pre, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d w = svd2.singularValues();
  w(2) = 0.0;
  return svd2.matrixU() * w.asDiagonal() * svd2.matrixV().transpose();
}

namespace {

// ORB-SLAM3's scoring of one transfer error: chi2 within `th` adds th_score - chi2 to the score
// and leaves the match an inlier; beyond it the match is an outlier.
bool ScoreTransfer(double chi2, double th, double th_score, double* score) {
  if (!(chi2 <= th)) return false;
  *score += th_score - chi2;
  return true;
}

// The score of a two-view model over n matches: `chi2s(i)` gives match i's two squared transfer
// errors (one per image, in units of sigma^2), each scored by ScoreTransfer; a match is an inlier
// when both are within `th`.
template <typename TransferErrors>
double ScoreMatches(size_t n, double th, double th_score, const TransferErrors& chi2s,
                    std::vector<bool>* inliers) {
  inliers->assign(n, false);
  double score = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const auto [chi1, chi2] = chi2s(i);
    const bool in1 = ScoreTransfer(chi1, th, th_score, &score);
    const bool in2 = ScoreTransfer(chi2, th, th_score, &score);
    (*inliers)[i] = in1 && in2;
  }
  return score;
}

}  // namespace

double ScoreHomography(const Eigen::Matrix3d& H21, const Eigen::Matrix3d& H12,
                       const std::vector<Eigen::Vector2d>& uv1,
                       const std::vector<Eigen::Vector2d>& uv2, double sigma,
                       std::vector<bool>* inliers) {
  const double th = 5.991;
  const double inv_sigma2 = 1.0 / (sigma * sigma);
  return ScoreMatches(
      uv1.size(), th, th,
      [&](size_t i) {
        // x2 transferred into image 1 by H12, x1 into image 2 by H21.
        const Eigen::Vector3d x2in1 = H12 * uv2[i].homogeneous();
        const Eigen::Vector3d x1in2 = H21 * uv1[i].homogeneous();
        return std::pair((uv1[i] - x2in1.hnormalized()).squaredNorm() * inv_sigma2,
                         (uv2[i] - x1in2.hnormalized()).squaredNorm() * inv_sigma2);
      },
      inliers);
}

double ScoreFundamental(const Eigen::Matrix3d& F21, const std::vector<Eigen::Vector2d>& uv1,
                        const std::vector<Eigen::Vector2d>& uv2, double sigma,
                        std::vector<bool>* inliers) {
  const double th = 3.841;
  const double th_score = 5.991;
  const double inv_sigma2 = 1.0 / (sigma * sigma);
  return ScoreMatches(
      uv1.size(), th, th_score,
      [&](size_t i) {
        const Eigen::Vector3d x1 = uv1[i].homogeneous(), x2 = uv2[i].homogeneous();
        // Distance of x2 to the epipolar line of x1 in image 2, and of x1 to x2's in image 1.
        const Eigen::Vector3d l2 = F21 * x1;
        const Eigen::Vector3d l1 = F21.transpose() * x2;
        const double num2 = l2.dot(x2);
        const double num1 = l1.dot(x1);
        return std::pair(num2 * num2 / l2.head<2>().squaredNorm() * inv_sigma2,
                         num1 * num1 / l1.head<2>().squaredNorm() * inv_sigma2);
      },
      inliers);
}

void DecomposeEssential(const Eigen::Matrix3d& E, Eigen::Matrix3d* R1, Eigen::Matrix3d* R2,
                        Eigen::Vector3d* t) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  *t = U.col(2).normalized();
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  *R1 = U * W * V.transpose();
  if (R1->determinant() < 0) *R1 = -*R1;
  *R2 = U * W.transpose() * V.transpose();
  if (R2->determinant() < 0) *R2 = -*R2;
}

bool DecomposeHomography(const Eigen::Matrix3d& H21, const Eigen::Matrix3d& K,
                         std::vector<HomographyMotion>* motions) {
  motions->clear();
  const Eigen::Matrix3d A = K.inverse() * H21 * K;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  const double s = U.determinant() * V.determinant();
  const double d1 = svd.singularValues()(0), d2 = svd.singularValues()(1),
               d3 = svd.singularValues()(2);
  if (!(d3 > 0) || d1 / d2 < 1.00001 || d2 / d3 < 1.00001) return false;

  const double d1s = d1 * d1, d2s = d2 * d2, d3s = d3 * d3;
  const double aux1 = std::sqrt((d1s - d2s) / (d1s - d3s));
  const double aux3 = std::sqrt((d2s - d3s) / (d1s - d3s));
  const double x1[] = {aux1, aux1, -aux1, -aux1};
  const double x3[] = {aux3, -aux3, aux3, -aux3};

  // Case d' = d2.
  const double aux_stheta = std::sqrt((d1s - d2s) * (d2s - d3s)) / ((d1 + d3) * d2);
  const double ctheta = (d2s + d1 * d3) / ((d1 + d3) * d2);
  const double stheta[] = {aux_stheta, -aux_stheta, -aux_stheta, aux_stheta};
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d Rp;
    Rp << ctheta, 0, -stheta[i], 0, 1, 0, stheta[i], 0, ctheta;
    HomographyMotion m;
    m.R = s * U * Rp * V.transpose();
    m.t = (U * Eigen::Vector3d(x1[i], 0, -x3[i]) * (d1 - d3)).normalized();
    m.n = V * Eigen::Vector3d(x1[i], 0, x3[i]);
    if (m.n.z() < 0) m.n = -m.n;
    motions->push_back(m);
  }
  // Case d' = -d2.
  const double aux_sphi = std::sqrt((d1s - d2s) * (d2s - d3s)) / ((d1 - d3) * d2);
  const double cphi = (d1 * d3 - d2s) / ((d1 - d3) * d2);
  const double sphi[] = {aux_sphi, -aux_sphi, -aux_sphi, aux_sphi};
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d Rp;
    Rp << cphi, 0, sphi[i], 0, -1, 0, sphi[i], 0, -cphi;
    HomographyMotion m;
    m.R = s * U * Rp * V.transpose();
    m.t = (U * Eigen::Vector3d(x1[i], 0, x3[i]) * (d1 + d3)).normalized();
    m.n = V * Eigen::Vector3d(x1[i], 0, x3[i]);
    if (m.n.z() < 0) m.n = -m.n;
    motions->push_back(m);
  }
  return true;
}

}  // namespace abslam
