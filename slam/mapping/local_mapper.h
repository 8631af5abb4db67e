// The local mapping stage of ORB-SLAM3 (docs/tracking.md): keyframe insertion
// with covisibility, recent point culling, new points triangulated with the best covisibles,
// fusion of duplicates, local bundle adjustment (Ceres via slam/optimize) and keyframe culling.
// Works in the keyframe's map frame; takes that map's mutex itself (policy: slam/map/map.h).
#pragma once

#include <atomic>
#include <mutex>
#include <vector>

#include "slam/map/map.h"

namespace abslam {

// Local BA's divergence check: a solution that moves a local keyframe (other than the map's
// origin) by more than kLocalBaMaxMoveSpacings times the median distance of the local keyframes
// to their nearest local neighbour has diverged (an under-constrained keyframe sliding off with
// its new points), and is discarded. Healthy runs move keyframes by about one spacing at most;
// diverged solutions move a new keyframe by a hundred spacings or more, and the map does not
// recover (figures in docs/tracking.md). solved_cam_from_world[i] is local[i]'s.
inline constexpr double kLocalBaMaxMoveSpacings = 10.0;
bool LocalBaDiverged(const std::vector<KeyFrame*>& local,
                     const std::vector<Rigid3d>& solved_cam_from_world, const KeyFrame* origin,
                     EntityId at_kf);

struct MappingOptions {
  int triangulation_neighbours = 30;  // mono: 30 best covisibles
  // Nearest-neighbour ratio of the triangulation search: the best descriptor distance on the
  // epipolar segment must be below this share of the second best. ORB-SLAM3 has no ratio test
  // there, as its BoW node already keeps look-alikes apart; the segment holds every keypoint
  // near the line, so repeated texture and snowflakes compete. A lower ratio rejects more of
  // them and leaves a thin map in low-contrast scenes; with the neighbours' depth prior below
  // shortening most segments, 0.8 keeps the map fed (docs/tracking.md has the figures).
  double triangulation_ratio = 0.8;
  int fuse_neighbours = 30;         // first-level targets of SearchInNeighbors
  int fuse_second_neighbours = 20;  // covisibles of each target also fused
  int ba_iterations = 10;           // single optimize(10) of ORB-SLAM3
  // Local BA stops before ba_iterations once an LM step lowers the cost by less than this share:
  // the last iterations of optimize(10) mostly move the map by a fraction of a pixel (the cost
  // and accuracy figures are in docs/tracking.md).
  double ba_function_tolerance = 1e-3;
  double redundancy = 0.9;  // keyframe culling: >90% points seen by 3+ others
  int max_culling_checks = 100;
  // The search for triangulation walks only the epipolar segment where a new point may lie (not
  // in ORB-SLAM3, whose BoW nodes bound the search instead): depths within the keyframe's scene
  // depth range widened by the two factors, and distances along the ray at which the parallax
  // check can pass, widened by parallax_distance_margin (slam/match/orb_matcher.h).
  bool restrict_epipolar_search = true;
  double scene_near_factor = 0.5;
  double scene_far_factor = 2.0;
  double parallax_distance_margin = 1.3;
  // Depth prior of a new point (not in ORB-SLAM3): a keypoint with at least
  // neighbour_depth_min mapped keypoints within neighbour_depth_radius px of it is searched only
  // at depths between theirs divided and multiplied by neighbour_depth_factor. Neighbours in an
  // image mostly lie on the same surface (a facade, the road), so this keeps the repeated
  // texture of that surface (windows, kerb stones) from matching at another depth along the
  // epipolar line, which two views alone cannot tell apart. 0 px: off.
  double neighbour_depth_radius = 40.0;
  int neighbour_depth_min = 3;
  double neighbour_depth_factor = 2.0;
  void Check() const;
};

struct MappingStats {
  int new_points = 0, culled_points = 0, fused = 0, culled_keyframes = 0, ba_outliers = 0;
  int ba_rejected = 0;  // local BAs discarded as diverged (local_ba.cc)
  // The work done, for the deterministic runner's model of a busy mapper: triangulation
  // candidates tested, fusion candidates projected, and the local BA's observations times the
  // iterations it ran.
  long triangulation_matches = 0, fuse_candidates = 0, ba_observation_iterations = 0;

  // Sums the work of several keyframes (one frame can hand over more than one).
  MappingStats& operator+=(const MappingStats& o) {
    new_points += o.new_points;
    culled_points += o.culled_points;
    fused += o.fused;
    culled_keyframes += o.culled_keyframes;
    ba_outliers += o.ba_outliers;
    ba_rejected += o.ba_rejected;
    triangulation_matches += o.triangulation_matches;
    fuse_candidates += o.fuse_candidates;
    ba_observation_iterations += o.ba_observation_iterations;
    return *this;
  }
};

class LocalMapper {
 public:
  explicit LocalMapper(const MappingOptions& options = {});

  // Runs the pipeline for one keyframe created by tracking. abort (may be null) interrupts the
  // triangulation loop and the bundle adjustment when a new keyframe is waiting.
  MappingStats ProcessKeyFrame(KeyFrame* kf, const std::atomic<bool>* abort = nullptr);

 private:
  void ProcessNewKeyFrame(KeyFrame* kf);
  void MapPointCulling(KeyFrame* kf, MappingStats* stats);
  void CreateNewMapPoints(KeyFrame* kf, const std::atomic<bool>* abort, MappingStats* stats);
  void SearchInNeighbors(KeyFrame* kf, MappingStats* stats);
  void LocalBundleAdjustment(KeyFrame* kf, std::unique_lock<std::mutex>* lock,
                             const std::atomic<bool>* abort, MappingStats* stats);
  void KeyFrameCulling(KeyFrame* kf, MappingStats* stats);

  MappingOptions options_;
  Map* recent_map_ = nullptr;
  std::vector<MapPoint*> recent_points_;
};

}  // namespace abslam
