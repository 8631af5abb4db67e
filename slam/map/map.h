// The Map owns its keyframes and map points (stable ids, allocation never moves or frees an
// entity while the map lives) and the Atlas owns the maps of a run. Positions are in the map's
// world frame (first keyframe = identity), in the arbitrary monocular scale set at init.
//
// Lock policy (single writer):
// - Every read or write of a map's entities happens with that map's mutex() held. No other
//   lock guards map data; there are no static mutexes. Lock order: at most one map mutex at a
//   time, except a merge, which holds the current map's and then the older map's while it
//   moves the older map into the current one; the mapping queue's own mutex is never held while
//   taking a map mutex.
// - The mapping stage is the only writer of structure and geometry: observations,
//   covisibility, spanning tree, poses, positions, bad flags, point creation and fusion.
// - Tracking reads, and writes only: the per-point visible/found counters, the tracking
//   scratch fields (track_*), allocating a new keyframe with CreateKeyFrame (not yet connected
//   to anything; mapping connects it), and the initial two-keyframe map, which it builds
//   while the map is empty and before mapping has seen it.
// - Mapping releases the mutex while Ceres solves a copied problem, then writes back under it,
//   and while loop closing queries the place index, which reads only structure that the mapping
//   thread alone writes (bad flags, covisibility), and tracking only reads.
// - Tracking takes the mutex with LockForTracking. While it waits, the mapping thread's long
//   work (triangulation against each neighbour, fusion into each target, the culling check of
//   each covisible keyframe, verification of each loop candidate) hands the map over at its
//   next YieldToTracking, so a frame waits for one unit of mapping work, not for a whole
//   keyframe's. A yield happens only where the mapping thread holds this one map mutex and its
//   own state does not depend on what tracking may write (counters, scratch fields, a new
//   unconnected keyframe).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "slam/map/keyframe.h"
#include "slam/map/map_point.h"

namespace abslam {

class Map {
 public:
  explicit Map(int id) : id_(id) {}
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;

  int id() const { return id_; }
  std::mutex& mutex() const { return mutex_; }
  // The tracking thread's lock of the map (see the lock policy above).
  std::unique_lock<std::mutex> LockForTracking() const;
  // Called with mutex() held, between units of long mapping work: when tracking waits for the
  // map, lets it take the map first and returns once the mutex is held again; otherwise returns
  // at once. Never called while another map's mutex is held (tracking, holding this map, may
  // wait for that one).
  void YieldToTracking() const;

  KeyFrame* CreateKeyFrame(const Frame& frame);
  MapPoint* CreateMapPoint(const Eigen::Vector3d& p_in_world, KeyFrame* reference_kf);
  // Remove from the active sets (the objects stay allocated; pointers held elsewhere stay valid).
  void EraseKeyFrame(KeyFrame* kf) { keyframes_.erase(kf); }
  void EraseMapPoint(MapPoint* point) { points_.erase(point); }

  std::vector<KeyFrame*> KeyFrames() const { return {keyframes_.begin(), keyframes_.end()}; }
  std::vector<MapPoint*> MapPoints() const { return {points_.begin(), points_.end()}; }
  int NumKeyFrames() const { return static_cast<int>(keyframes_.size()); }
  int NumMapPoints() const { return static_cast<int>(points_.size()); }
  KeyFrame* origin() const { return origin_; }
  EntityId max_kf_id() const { return next_kf_id_ - 1; }

  // A discarded map (reset before it grew, docs/tracking.md, or merged into another) never
  // provides the trajectory.
  bool discarded() const { return discarded_; }
  void SetDiscarded() { discarded_ = true; }

  // Map merging: moves every keyframe and point of `other` (allocated or culled) into this map,
  // poses and positions taken into this map's world by this_world_from_other. Their ids are
  // shifted past this map's (one offset for all, so the order within `other` is kept and every
  // ById container stays sorted); structure (observations, covisibility, spanning tree) comes
  // along unchanged. `other` is left empty, discarded, merged_into() this map. The caller holds
  // this map's mutex; no stage may touch `other` meanwhile (an inactive map has no writer but
  // the mapping thread, which merges).
  void Absorb(Map* other, const Sim3d& this_world_from_other);
  // The map this one was merged into (nullptr: none) and the scale of the merge's similarity.
  Map* merged_into() const { return merged_into_; }
  double merged_scale() const { return merged_scale_; }

 private:
  int id_;
  mutable std::mutex mutex_;
  mutable std::atomic<int> tracking_waits_{0};  // tracking threads inside LockForTracking
  std::vector<std::unique_ptr<KeyFrame>> kf_storage_;
  std::vector<std::unique_ptr<MapPoint>> point_storage_;
  std::set<KeyFrame*, ById> keyframes_;
  std::set<MapPoint*, ById> points_;
  EntityId next_kf_id_ = 1, next_point_id_ = 1;
  KeyFrame* origin_ = nullptr;
  bool discarded_ = false;
  Map* merged_into_ = nullptr;
  double merged_scale_ = 1.0;
};

// All maps of a run; the last one is active. Owned by the system; tracking creates new maps.
class Atlas {
 public:
  Map* active() const { return maps_.empty() ? nullptr : maps_.back().get(); }
  Map* CreateMap();
  const std::vector<std::unique_ptr<Map>>& maps() const { return maps_; }
  // The non-discarded map with the most keyframes (ties: the earlier map), or nullptr.
  Map* LargestMap() const;

 private:
  std::vector<std::unique_ptr<Map>> maps_;
};

}  // namespace abslam
