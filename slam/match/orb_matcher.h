// ORB descriptor matching of ORB-SLAM3 (docs/tracking.md) without a BoW
// vocabulary: search for initialisation, projection searches (motion model, local map,
// relocalisation), brute-force descriptor matching with the ratio test (reference keyframe,
// relocalisation), search for triangulation with the epipolar check, and fusion.
// Pixels are undistorted; poses cam_from_world. Callers hold the map mutex.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "slam/map/frame.h"
#include "slam/map/keyframe.h"
#include "slam/map/map_point.h"

namespace abslam {

constexpr int kThHigh = 100;  // TH_HIGH
constexpr int kThLow = 50;    // TH_LOW
constexpr int kHistoLength = 30;

// ORB-SLAM's Frame::isInFrustum: depth > 0, inside the image, distance within the point's
// scale-invariance range and viewing angle with cos >= view_cos_limit (0.5 = 60 degrees).
// On success fills the point's track_* scratch fields (projection, level, view cos).
bool IsInFrustum(const Frame& frame, MapPoint* point, double view_cos_limit);

// Where a new point may lie, for the search for triangulation: its depth (z in the first
// keyframe's camera, map units) and the least parallax its two rays must have. The parallax limit
// bounds the distance along each ray exactly: in the triangle (c1, c2, X) with baseline b and
// angle a1 at c1 between the ray and the baseline, parallax >= g means
// b cos(a1) <= |X - c1| <= b (sin(a1) cot(g) + cos(a1)) (law of sines; the lower end from g < 90
// degrees). distance_margin widens that range on both sides for measurement noise.
struct TriangulationLimits {
  double min_depth = 0.0;
  double max_depth = std::numeric_limits<double>::infinity();
  double max_cos_parallax = 1.0;  // 1: no parallax limit; ORB-SLAM3 triangulates below 0.9998
  double distance_margin = 1.2;
  // Optional depth range per keypoint of kf1 (size kf1->N(); nullopt: none), intersected with
  // the limits above for that keypoint's segment.
  const std::vector<std::optional<KeyFrame::DepthRange>>* keypoint_depth = nullptr;
};

class OrbMatcher {
 public:
  explicit OrbMatcher(double nn_ratio = 0.6, bool check_orientation = true)
      : nn_ratio_(nn_ratio), check_orientation_(check_orientation) {}

  // Octave-0 keypoints of f1 against f2 within `window` px of prev_matched[i1] (updated with the
  // matched positions). matches12[i1] = index in f2 or -1. Returns the number of matches.
  int SearchForInitialization(const Frame& f1, const Frame& f2,
                              std::vector<cv::Point2f>* prev_matched, std::vector<int>* matches12,
                              int window) const;

  // Motion model: the last frame's map points projected with cur->cam_from_world, radius
  // th * scale(last octave), octaves [o-1, o+1], best <= TH_HIGH, no ratio test.
  int SearchByProjection(Frame* cur, const Frame& last, double th) const;

  // Local map: points whose track_in_view is set (IsInFrustum), radius by viewing cos
  // (2.5 or 4) times th (when th != 1) times scale(predicted level); levels [p-1, p].
  int SearchByProjection(Frame* cur, const std::vector<MapPoint*>& points, double th) const;

  // Relocalisation: the keyframe's points not in already_found, projected with cur's pose.
  int SearchByProjection(Frame* cur, const KeyFrame* kf,
                         const std::set<MapPoint*, ById>& already_found, double th,
                         int orb_dist) const;

  // Brute force (the BoW replacement): every good map point of kf against every keypoint of f,
  // best <= TH_LOW and best < nn_ratio * second, one point per keypoint (the closer wins), then
  // the rotation histogram. matches[i] = map point for keypoint i of f, or nullptr.
  int SearchByDescriptors(const KeyFrame* kf, const Frame& f,
                          std::vector<MapPoint*>* matches) const;

  // Keypoints without map points in both keyframes, matched under the epipolar constraint
  // (distance^2 < 3.84 sigma2 in kf2, away from the epipole), best <= TH_LOW with the ratio,
  // rotation histogram. F12: x1^T F12 x2 = 0 in undistorted pixels.
  int SearchForTriangulation(const KeyFrame* kf1, const KeyFrame* kf2, const Eigen::Matrix3d& F12,
                             std::vector<std::pair<int, int>>* matches) const;
  // The same, searching only the epipolar segment in kf2 that the ray of each kf1 keypoint
  // projects to within `limits` (depth, parallax), clipped to positive depth in kf2. The default
  // limits keep just that cheirality.
  int SearchForTriangulation(const KeyFrame* kf1, const KeyFrame* kf2, const Eigen::Matrix3d& F12,
                             const TriangulationLimits& limits,
                             std::vector<std::pair<int, int>>* matches) const;

  // Projects points into kf; replaces (more observations wins) or adds observations.
  // Returns the number of fused points. Writes the map (mapping stage only).
  int Fuse(KeyFrame* kf, const std::vector<MapPoint*>& points, double th = 3.0) const;

  // Radius factor of the local-map search by viewing cos.
  static double RadiusByViewingCos(double view_cos) { return view_cos > 0.998 ? 2.5 : 4.0; }

 private:
  double nn_ratio_;
  bool check_orientation_;
};

// Removes, in place, matches whose rotation is inconsistent: `angle_diff` per entry of `ids`;
// entries rejected get ids[k] = -1. Wraps slam/match/rotation_histogram.h.
void FilterByRotation(const std::vector<float>& angle_diff, std::vector<int>* ids);

}  // namespace abslam
