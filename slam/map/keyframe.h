// A keyframe: a frame kept in the map, with its pose (cam_from_world), the map point observed
// by each keypoint, its covisibility edges (weight = shared map points, edges at >= 15) and its
// spanning-tree parent. Owned by a Map; see map.h for the lock policy.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "slam/map/frame.h"
#include "slam/map/map_point.h"

namespace abslam {

class KeyFrame {
 public:
  KeyFrame(EntityId id, const Frame& frame, Map* map);

  EntityId id() const { return id_; }
  EntityId frame_id() const { return frame_id_; }
  int64_t timestamp_ns() const { return timestamp_ns_; }
  Map* map() const { return map_; }

  const Rigid3d& cam_from_world() const { return cam_from_world_; }
  const Rigid3d& world_from_cam() const { return world_from_cam_; }
  Eigen::Vector3d CameraCenter() const { return world_from_cam_.translation; }
  void SetPose(const Rigid3d& cam_from_world);

  int N() const { return static_cast<int>(keypoints.size()); }
  std::vector<int> GetFeaturesInArea(double x, double y, double r, int min_level = -1,
                                     int max_level = -1) const {
    return grid.InArea(keypoints_un, x, y, r, min_level, max_level);
  }
  bool IsInImage(double x, double y) const { return bounds.Contains(x, y); }

  // Map point observations by keypoint index.
  const std::vector<MapPoint*>& map_points() const { return map_points_; }
  MapPoint* MapPointAt(int index) const { return map_points_[index]; }
  void SetMapPoint(int index, MapPoint* point) { map_points_[index] = point; }
  void EraseMapPointMatch(int index) { map_points_[index] = nullptr; }
  void EraseMapPointMatch(MapPoint* point);
  // Good map points with at least `min_obs` observations.
  int TrackedMapPoints(int min_obs) const;

  // Covisibility graph.
  void UpdateConnections();
  void AddConnection(KeyFrame* kf, int weight);
  void EraseConnection(KeyFrame* kf);
  std::vector<KeyFrame*> GetBestCovisibles(int n) const;
  std::vector<KeyFrame*> GetCovisibles() const { return ordered_connected_; }
  std::vector<KeyFrame*> GetCovisiblesByWeight(int min_weight) const;
  int Weight(KeyFrame* kf) const;
  const std::map<KeyFrame*, int, ById>& connections() const { return connected_weights_; }

  // Spanning tree.
  KeyFrame* parent() const { return parent_; }
  const std::set<KeyFrame*, ById>& children() const { return children_; }
  void ChangeParent(KeyFrame* parent);
  void EraseChild(KeyFrame* kf) { children_.erase(kf); }
  // For a culled keyframe: its pose relative to its parent at the time it was culled.
  const Rigid3d& cam_from_parent() const { return cam_from_parent_; }

  // Map merging (Map::Absorb): the keyframe joins `map` under id + id_offset, its pose taken
  // into the new world by new_world_from_old (a similarity; the camera frame takes its scale).
  // A culled keyframe's offset to its parent is scaled with it; mapping's scratch marks reset.
  void MoveToMap(Map* map, EntityId id_offset, const Sim3d& new_world_from_old);

  bool bad() const { return bad_; }
  // Removes the keyframe from the map: connections, observations, spanning tree (children are
  // re-attached to the best covisible candidates). The object itself stays allocated.
  void SetBadFlag();

  // Median depth of the observed points (q = 2: median).
  double ComputeSceneMedianDepth(int q = 2) const;
  // Smallest and largest depth (z in this camera) of the good points in front of it; nullopt
  // when there are none.
  struct DepthRange {
    double min_depth = 0, max_depth = 0;
  };
  std::optional<DepthRange> ComputeSceneDepthRange() const;
  // For each keypoint without a map point: the depth range of the good points observed at the
  // keypoints within radius_px of it (square window, any octave), when at least min_neighbours
  // of them lie in front of the camera; nullopt otherwise, and for keypoints that have a point.
  std::vector<std::optional<DepthRange>> NeighbourDepthRanges(double radius_px,
                                                              int min_neighbours) const;

  // Immutable frame data.
  PinholeCamera camera;
  std::shared_ptr<const ScalePyramid> pyramid;
  ImageBounds bounds;
  std::vector<cv::KeyPoint> keypoints, keypoints_un;
  cv::Mat descriptors;
  FeatureGrid grid;

  // AB mode (Flow.triangulate): KLT correspondences to an earlier keyframe, pairs (keypoint
  // here, keypoint in flow_link_kf), written by tracking before mapping receives the keyframe.
  KeyFrame* flow_link_kf = nullptr;
  std::vector<std::pair<int, int>> flow_links;

  // Scratch fields (written under the map mutex by the stage named).
  EntityId track_reference_for_frame = 0;             // tracking: local keyframes
  EntityId reloc_query = 0;                           // tracking: relocalisation candidates
  EntityId fuse_target_for_kf = 0;                    // mapping
  EntityId ba_local_for_kf = 0, ba_fixed_for_kf = 0;  // mapping

 private:
  void UpdateBestCovisibles();

  EntityId id_, frame_id_;
  int64_t timestamp_ns_;
  Map* map_;
  Rigid3d cam_from_world_, world_from_cam_;
  std::vector<MapPoint*> map_points_;
  std::map<KeyFrame*, int, ById> connected_weights_;
  std::vector<KeyFrame*> ordered_connected_;
  std::vector<int> ordered_weights_;
  KeyFrame* parent_ = nullptr;
  std::set<KeyFrame*, ById> children_;
  bool first_connection_ = true;
  bool bad_ = false;
  Rigid3d cam_from_parent_;
};

}  // namespace abslam
