// ORB-SLAM3's TwoViewReconstruction (docs/tracking.md), written from the
// description: RANSAC over shared 8-point sets for H and F, model selection, decomposition and
// CheckRT. Double precision throughout.
#include "slam/solve/two_view.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "slam/solve/epipolar.h"
#include "slam/solve/triangulation.h"
#include "slam/util/error.h"
#include "spdlog/spdlog.h"

namespace abslam {

void TwoViewOptions::Check() const {
  Require(sigma_px > 0, "TwoViewOptions.sigma_px must be > 0");
  Require(ransac_iterations > 0, "TwoViewOptions.ransac_iterations must be > 0");
  Require(min_parallax_deg >= 0, "TwoViewOptions.min_parallax_deg must be >= 0");
  Require(min_triangulated >= 0, "TwoViewOptions.min_triangulated must be >= 0");
  Require(homography_ratio > 0 && homography_ratio < 1,
          "TwoViewOptions.homography_ratio must be in (0, 1)");
}

namespace {

constexpr double kCosParallaxMax = 0.99998;  // ~0.36 deg: below it a point counts as triangulated

using Sets = std::vector<std::array<int, 8>>;

// 8 distinct indices per iteration, drawn without replacement from all matches.
Sets MakeSets(int n, int iterations, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Sets sets(iterations);
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  for (auto& set : sets) {
    std::vector<int> available = all;
    for (int j = 0; j < 8; ++j) {
      const int k = static_cast<int>(rng() % available.size());
      set[j] = available[k];
      available[k] = available.back();
      available.pop_back();
    }
  }
  return sets;
}

struct ModelFit {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();  // H21 or F21
  double score = 0.0;
  std::vector<bool> inliers;
};

// ORB-SLAM3's RANSAC over the 8-point sets: `fit` makes a model from a set's normalised points
// and scores it on all matches (false: the model is unusable); the best score wins.
template <typename Fit>
ModelFit BestOfSets(size_t n, const NormalizedPoints& n1, const NormalizedPoints& n2,
                    const Sets& sets, Fit fit) {
  ModelFit best;
  best.inliers.assign(n, false);
  std::vector<Eigen::Vector2d> s1(8), s2(8);
  std::vector<bool> inliers;
  Eigen::Matrix3d M;
  double score = 0.0;
  for (const auto& set : sets) {
    for (int j = 0; j < 8; ++j) {
      s1[j] = n1.points[set[j]];
      s2[j] = n2.points[set[j]];
    }
    if (!fit(s1, s2, &M, &score, &inliers)) continue;
    if (score > best.score) {
      best.M = M;
      best.score = score;
      best.inliers = inliers;
    }
  }
  return best;
}

ModelFit FindHomography(const std::vector<Eigen::Vector2d>& uv1,
                        const std::vector<Eigen::Vector2d>& uv2, const NormalizedPoints& n1,
                        const NormalizedPoints& n2, const Sets& sets, double sigma) {
  const Eigen::Matrix3d T2_inv = n2.T.inverse();
  return BestOfSets(
      uv1.size(), n1, n2, sets,
      [&](const std::vector<Eigen::Vector2d>& s1, const std::vector<Eigen::Vector2d>& s2,
          Eigen::Matrix3d* H21, double* score, std::vector<bool>* inliers) {
        *H21 = T2_inv * ComputeHomographyDlt(s1, s2) * n1.T;
        const Eigen::Matrix3d H12 = H21->inverse();
        if (!H12.allFinite()) return false;
        *score = ScoreHomography(*H21, H12, uv1, uv2, sigma, inliers);
        return true;
      });
}

ModelFit FindFundamental(const std::vector<Eigen::Vector2d>& uv1,
                         const std::vector<Eigen::Vector2d>& uv2, const NormalizedPoints& n1,
                         const NormalizedPoints& n2, const Sets& sets, double sigma) {
  return BestOfSets(
      uv1.size(), n1, n2, sets,
      [&](const std::vector<Eigen::Vector2d>& s1, const std::vector<Eigen::Vector2d>& s2,
          Eigen::Matrix3d* F21, double* score, std::vector<bool>* inliers) {
        *F21 = n2.T.transpose() * ComputeFundamental8Point(s1, s2) * n1.T;
        *score = ScoreFundamental(*F21, uv1, uv2, sigma, inliers);
        return true;
      });
}

// Least-squares re-fit on the inliers (normalised coordinates), kept while the score rises.
void RefineOnInliers(bool homography, const std::vector<Eigen::Vector2d>& uv1,
                     const std::vector<Eigen::Vector2d>& uv2, const NormalizedPoints& n1,
                     const NormalizedPoints& n2, double sigma, ModelFit* fit) {
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Eigen::Vector2d> s1, s2;
    for (size_t i = 0; i < uv1.size(); ++i) {
      if (!fit->inliers[i]) continue;
      s1.push_back(n1.points[i]);
      s2.push_back(n2.points[i]);
    }
    if (s1.size() < 8) return;
    ModelFit refined;
    if (homography) {
      refined.M = n2.T.inverse() * ComputeHomographyDlt(s1, s2) * n1.T;
      const Eigen::Matrix3d H12 = refined.M.inverse();
      if (!H12.allFinite()) return;
      refined.score = ScoreHomography(refined.M, H12, uv1, uv2, sigma, &refined.inliers);
    } else {
      refined.M = n2.T.transpose() * ComputeFundamental8Point(s1, s2) * n1.T;
      refined.score = ScoreFundamental(refined.M, uv1, uv2, sigma, &refined.inliers);
    }
    if (!(refined.score > fit->score)) return;
    *fit = std::move(refined);
  }
}

struct CheckRtResult {
  int num_good = 0;
  double parallax_deg = 0.0;
  std::vector<Eigen::Vector3d> p_in_cam1;
  std::vector<bool> good;  // triangulated with enough parallax
};

// Triangulates the inliers under the hypothesis cam2_from_cam1 = [R|t] and counts the points
// in front of both cameras with reprojection error^2 <= th2 in both images.
CheckRtResult CheckRt(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                      const std::vector<Eigen::Vector2d>& uv1,
                      const std::vector<Eigen::Vector2d>& uv2, const std::vector<bool>& inliers,
                      const Eigen::Matrix3d& K, double th2) {
  const size_t n = uv1.size();
  CheckRtResult out;
  out.p_in_cam1.assign(n, Eigen::Vector3d::Zero());
  out.good.assign(n, false);
  const double fx = K(0, 0), fy = K(1, 1), cx = K(0, 2), cy = K(1, 2);
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero();
  P1.leftCols<3>() = K;
  Eigen::Matrix<double, 3, 4> P2;
  P2.leftCols<3>() = K * R;
  P2.col(3) = K * t;
  const Eigen::Vector3d O2 = -R.transpose() * t;
  std::vector<double> cos_parallax;
  cos_parallax.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (!inliers[i]) continue;
    const std::optional<Eigen::Vector3d> p = TriangulateDlt(P1, P2, uv1[i], uv2[i]);
    if (!p || !p->allFinite()) continue;
    const Eigen::Vector3d& p1 = *p;
    const Eigen::Vector3d normal1 = p1;
    const Eigen::Vector3d normal2 = p1 - O2;
    const double cos_par = normal1.dot(normal2) / (normal1.norm() * normal2.norm());
    if (p1.z() <= 0 && cos_par < kCosParallaxMax) continue;
    const Eigen::Vector3d p2 = R * p1 + t;
    if (p2.z() <= 0 && cos_par < kCosParallaxMax) continue;
    const Eigen::Vector2d im1(fx * p1.x() / p1.z() + cx, fy * p1.y() / p1.z() + cy);
    if ((im1 - uv1[i]).squaredNorm() > th2) continue;
    const Eigen::Vector2d im2(fx * p2.x() / p2.z() + cx, fy * p2.y() / p2.z() + cy);
    if ((im2 - uv2[i]).squaredNorm() > th2) continue;
    cos_parallax.push_back(cos_par);
    out.p_in_cam1[i] = p1;
    ++out.num_good;
    if (cos_par < kCosParallaxMax) out.good[i] = true;
  }
  if (out.num_good > 0) {
    std::sort(cos_parallax.begin(), cos_parallax.end());
    const size_t idx = std::min<size_t>(50, cos_parallax.size() - 1);
    out.parallax_deg = std::acos(std::clamp(cos_parallax[idx], -1.0, 1.0)) * 180.0 / M_PI;
  }
  return out;
}

int CountTrue(const std::vector<bool>& v) {
  return static_cast<int>(std::count(v.begin(), v.end(), true));
}

TwoViewResult MakeResult(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, CheckRtResult&& check,
                         bool used_homography) {
  TwoViewResult r;
  r.cam2_from_cam1 = Rigid3d(R, t);
  r.p_in_cam1 = std::move(check.p_in_cam1);
  r.triangulated = std::move(check.good);
  r.num_triangulated = CountTrue(r.triangulated);
  r.parallax_deg = check.parallax_deg;
  r.used_homography = used_homography;
  return r;
}

std::optional<TwoViewResult> ReconstructF(const ModelFit& fit, const Eigen::Matrix3d& K,
                                          const std::vector<Eigen::Vector2d>& uv1,
                                          const std::vector<Eigen::Vector2d>& uv2,
                                          const TwoViewOptions& o) {
  const int n_inliers = CountTrue(fit.inliers);
  const Eigen::Matrix3d E = K.transpose() * fit.M * K;
  Eigen::Matrix3d R1, R2;
  Eigen::Vector3d t;
  DecomposeEssential(E, &R1, &R2, &t);
  const Eigen::Matrix3d Rs[4] = {R1, R2, R1, R2};
  const Eigen::Vector3d ts[4] = {t, t, -t, -t};
  const double th2 = 4.0 * o.sigma_px * o.sigma_px;
  std::vector<CheckRtResult> checks;
  int max_good = 0;
  for (int i = 0; i < 4; ++i) {
    checks.push_back(CheckRt(Rs[i], ts[i], uv1, uv2, fit.inliers, K, th2));
    max_good = std::max(max_good, checks.back().num_good);
  }
  const int min_good = std::max(static_cast<int>(0.9 * n_inliers), o.min_triangulated);
  int num_similar = 0;
  for (const auto& c : checks) num_similar += c.num_good > 0.7 * max_good ? 1 : 0;
  double best_parallax = 0.0;
  for (const auto& c : checks) {
    if (c.num_good == max_good) best_parallax = c.parallax_deg;
  }
  spdlog::debug("two-view F: inliers {} good {} {} {} {} similar {} parallax {:.2f}", n_inliers,
                checks[0].num_good, checks[1].num_good, checks[2].num_good, checks[3].num_good,
                num_similar, best_parallax);
  if (max_good < min_good || num_similar > 1) return std::nullopt;
  for (int i = 0; i < 4; ++i) {
    if (checks[i].num_good != max_good) continue;
    if (!(checks[i].parallax_deg > o.min_parallax_deg)) return std::nullopt;
    return MakeResult(Rs[i], ts[i], std::move(checks[i]), false);
  }
  return std::nullopt;
}

std::optional<TwoViewResult> ReconstructH(const ModelFit& fit, const Eigen::Matrix3d& K,
                                          const std::vector<Eigen::Vector2d>& uv1,
                                          const std::vector<Eigen::Vector2d>& uv2,
                                          const TwoViewOptions& o) {
  const int n_inliers = CountTrue(fit.inliers);
  std::vector<HomographyMotion> motions;
  if (!DecomposeHomography(fit.M, K, &motions)) return std::nullopt;
  const double th2 = 4.0 * o.sigma_px * o.sigma_px;
  int best_good = 0, second_good = 0, best_idx = -1;
  CheckRtResult best;
  for (size_t i = 0; i < motions.size(); ++i) {
    CheckRtResult c = CheckRt(motions[i].R, motions[i].t, uv1, uv2, fit.inliers, K, th2);
    if (c.num_good > best_good) {
      second_good = best_good;
      best_good = c.num_good;
      best_idx = static_cast<int>(i);
      best = std::move(c);
    } else if (c.num_good > second_good) {
      second_good = c.num_good;
    }
  }
  spdlog::debug("two-view H: inliers {} best {} second {} parallax {:.2f}", n_inliers, best_good,
                second_good, best.parallax_deg);
  if (best_idx < 0) return std::nullopt;
  if (second_good < 0.75 * best_good && best.parallax_deg >= o.min_parallax_deg &&
      best_good > o.min_triangulated && best_good > 0.9 * n_inliers) {
    return MakeResult(motions[best_idx].R, motions[best_idx].t, std::move(best), true);
  }
  return std::nullopt;
}

}  // namespace

std::optional<TwoViewResult> ReconstructTwoView(const Eigen::Matrix3d& K,
                                                const std::vector<Eigen::Vector2d>& uv1,
                                                const std::vector<Eigen::Vector2d>& uv2,
                                                const TwoViewOptions& options) {
  options.Check();
  Require(uv1.size() == uv2.size(), "ReconstructTwoView: uv1 and uv2 differ in size");
  const int n = static_cast<int>(uv1.size());
  if (n < 8) return std::nullopt;
  const Sets sets = MakeSets(n, options.ransac_iterations, options.seed);
  const NormalizedPoints n1 = NormalizePoints(uv1);
  const NormalizedPoints n2 = NormalizePoints(uv2);
  // ORB-SLAM3 runs H and F on two threads; sequential here keeps the frame budget predictable.
  ModelFit h = FindHomography(uv1, uv2, n1, n2, sets, options.sigma_px);
  ModelFit f = FindFundamental(uv1, uv2, n1, n2, sets, options.sigma_px);
  const double denom = h.score + f.score;
  if (!(denom > 0)) return std::nullopt;
  // Selection uses the RANSAC scores, as ORB-SLAM3 does; refinement only serves the decomposition.
  const double rh = h.score / denom;
  spdlog::debug("two-view: SH {:.1f} SF {:.1f} RH {:.3f}", h.score, f.score, rh);
  const bool use_h = rh > options.homography_ratio;
  for (int attempt = 0; attempt < (options.fallback_to_other_model ? 2 : 1); ++attempt) {
    const bool homography = attempt == 0 ? use_h : !use_h;
    ModelFit& fit = homography ? h : f;
    if (options.refine_on_inliers)
      RefineOnInliers(homography, uv1, uv2, n1, n2, options.sigma_px, &fit);
    std::optional<TwoViewResult> r = homography ? ReconstructH(fit, K, uv1, uv2, options)
                                                : ReconstructF(fit, K, uv1, uv2, options);
    if (r) return r;
  }
  return std::nullopt;
}

}  // namespace abslam
