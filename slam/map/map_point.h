// A 3D landmark: position in the world (map) frame in map units, its observations by
// keyframes, the distinctive descriptor, the mean viewing direction (normal) and the distance
// range over which it can be detected. Owned by a Map; see map.h for the lock policy.
#pragma once

#include <Eigen/Core>
#include <map>
#include <opencv2/core.hpp>

#include "slam/map/frame.h"

namespace abslam {

class Map;

// Orders entities by their stable id so that every iteration is deterministic.
struct ById {
  template <typename T>
  bool operator()(const T* a, const T* b) const {
    return a->id() < b->id();
  }
};

class MapPoint {
 public:
  MapPoint(EntityId id, const Eigen::Vector3d& p_in_world, KeyFrame* reference_kf, Map* map);

  EntityId id() const { return id_; }
  Map* map() const { return map_; }
  EntityId first_kf_id() const { return first_kf_id_; }

  const Eigen::Vector3d& position() const { return p_in_world_; }
  void SetPosition(const Eigen::Vector3d& p) { p_in_world_ = p; }

  // Observations: keyframe -> keypoint index in it.
  const std::map<KeyFrame*, int, ById>& observations() const { return observations_; }
  int NumObservations() const { return static_cast<int>(observations_.size()); }
  void AddObservation(KeyFrame* kf, int index);
  // Removes the observation; returns true when the point went bad (2 or fewer left).
  bool EraseObservation(KeyFrame* kf);
  int IndexIn(const KeyFrame* kf) const;
  bool IsInKeyFrame(const KeyFrame* kf) const { return IndexIn(kf) >= 0; }

  // The observed descriptor with the least median Hamming distance to the others.
  void ComputeDistinctiveDescriptor();
  const cv::Mat& descriptor() const { return descriptor_; }
  void SetDescriptor(const cv::Mat& d) { descriptor_ = d.clone(); }
  // Mean viewing direction and the scale-invariance distance range, from the reference keyframe.
  void UpdateNormalAndDepth();
  const Eigen::Vector3d& normal() const { return normal_; }
  double MinDistanceInvariance() const { return 0.8 * min_distance_; }
  double MaxDistanceInvariance() const { return 1.2 * max_distance_; }
  double max_distance() const { return max_distance_; }
  int PredictLevel(double distance, const ScalePyramid& pyramid) const {
    return pyramid.PredictLevel(distance, max_distance_);
  }

  // Tracking statistics: frames in whose frustum the point was, frames that matched it.
  void IncreaseVisible(int n = 1) { n_visible_ += n; }
  void IncreaseFound(int n = 1) { n_found_ += n; }
  double FoundRatio() const { return double(n_found_) / std::max(1, n_visible_); }
  int n_found() const { return n_found_; }

  // Map merging (Map::Absorb): the point joins `map` under id + id_offset (its first keyframe's
  // id shifted by kf_id_offset), its position and distance range taken into the new world by
  // new_world_from_old; mapping's scratch marks reset.
  void MoveToMap(Map* map, EntityId id_offset, EntityId kf_id_offset,
                 const Sim3d& new_world_from_old);

  bool bad() const { return bad_; }
  // Marks the point bad, removes it from its keyframes and from the map.
  void SetBadFlag();
  // Moves all observations to `other` (duplicate fusion) and marks this point bad.
  void Replace(MapPoint* other);
  MapPoint* replaced() const { return replaced_; }
  // Follows replacement chains; nullptr when the end is bad.
  MapPoint* Resolve();
  KeyFrame* reference_kf() const { return reference_kf_; }

  // Scratch fields of the tracking stage (written under the map mutex by tracking only).
  EntityId track_reference_for_frame = 0;
  EntityId last_frame_seen = 0;
  bool track_in_view = false;
  double track_proj_x = 0, track_proj_y = 0, track_view_cos = 0;
  int track_scale_level = 0;
  // Scratch fields of the mapping stage.
  EntityId fuse_candidate_for_kf = 0;
  EntityId ba_local_for_kf = 0;

 private:
  EntityId id_;
  EntityId first_kf_id_;
  Map* map_;
  Eigen::Vector3d p_in_world_;
  std::map<KeyFrame*, int, ById> observations_;
  cv::Mat descriptor_;
  Eigen::Vector3d normal_ = Eigen::Vector3d::Zero();
  double min_distance_ = 0, max_distance_ = 0;
  KeyFrame* reference_kf_;
  int n_visible_ = 1, n_found_ = 1;
  bool bad_ = false;
  MapPoint* replaced_ = nullptr;
};

}  // namespace abslam
