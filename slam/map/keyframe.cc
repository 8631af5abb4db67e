#include "slam/map/keyframe.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "slam/map/map.h"

namespace abslam {

namespace {

// The depth (z in the camera) of a keyframe's map points, for the scene-depth statistics below.
class PointDepth {
 public:
  explicit PointDepth(const Rigid3d& cam_from_world)
      : r2_(cam_from_world.RotationMatrix().row(2).transpose()),
        t2_(cam_from_world.translation.z()) {}
  // nullopt for no point or a bad one; the depth may be negative (behind the camera).
  std::optional<double> operator()(const MapPoint* p) const {
    if (!p || p->bad()) return std::nullopt;
    return r2_.dot(p->position()) + t2_;
  }

 private:
  Eigen::Vector3d r2_;
  double t2_;
};

}  // namespace

KeyFrame::KeyFrame(EntityId id, const Frame& frame, Map* map)
    : camera(frame.camera),
      pyramid(frame.pyramid),
      bounds(frame.bounds),
      keypoints(frame.keypoints),
      keypoints_un(frame.keypoints_un),
      descriptors(frame.descriptors.clone()),
      grid(frame.grid),
      id_(id),
      frame_id_(frame.id),
      timestamp_ns_(frame.timestamp_ns),
      map_(map),
      map_points_(frame.map_points) {
  SetPose(frame.cam_from_world.value_or(Rigid3d()));
}

void KeyFrame::SetPose(const Rigid3d& cam_from_world) {
  cam_from_world_ = cam_from_world;
  world_from_cam_ = cam_from_world.Inverse();
}

void KeyFrame::MoveToMap(Map* map, EntityId id_offset, const Sim3d& new_world_from_old) {
  id_ += id_offset;
  map_ = map;
  SetPose(new_world_from_old.Apply(world_from_cam_).Inverse());
  cam_from_parent_.translation *= new_world_from_old.scale;
  fuse_target_for_kf = ba_local_for_kf = ba_fixed_for_kf = 0;
}

void KeyFrame::EraseMapPointMatch(MapPoint* point) {
  const int index = point->IndexIn(this);
  if (index >= 0 && map_points_[index] == point) map_points_[index] = nullptr;
}

int KeyFrame::TrackedMapPoints(int min_obs) const {
  int n = 0;
  for (MapPoint* p : map_points_) {
    if (p && !p->bad() && p->NumObservations() >= min_obs) ++n;
  }
  return n;
}

void KeyFrame::AddConnection(KeyFrame* kf, int weight) {
  auto it = connected_weights_.find(kf);
  if (it != connected_weights_.end() && it->second == weight) return;
  connected_weights_[kf] = weight;
  UpdateBestCovisibles();
}

void KeyFrame::EraseConnection(KeyFrame* kf) {
  if (connected_weights_.erase(kf)) UpdateBestCovisibles();
}

void KeyFrame::UpdateBestCovisibles() {
  std::vector<std::pair<int, KeyFrame*>> pairs;
  pairs.reserve(connected_weights_.size());
  for (auto& [kf, w] : connected_weights_) pairs.emplace_back(w, kf);
  // Highest weight first; equal weights by ascending id (deterministic).
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  ordered_connected_.clear();
  ordered_weights_.clear();
  for (auto& [w, kf] : pairs) {
    ordered_connected_.push_back(kf);
    ordered_weights_.push_back(w);
  }
}

void KeyFrame::UpdateConnections() {
  std::map<KeyFrame*, int, ById> counter;
  for (MapPoint* p : map_points_) {
    if (!p || p->bad()) continue;
    for (auto& [kf, index] : p->observations()) {
      if (kf == this || kf->bad()) continue;
      counter[kf]++;
    }
  }
  if (counter.empty()) return;
  int max_weight = 0;
  KeyFrame* best = nullptr;
  std::vector<std::pair<int, KeyFrame*>> pairs;
  constexpr int kMinWeight = 15;  // docs/tracking.md
  for (auto& [kf, w] : counter) {
    if (w > max_weight) {
      max_weight = w;
      best = kf;
    }
    if (w >= kMinWeight) {
      pairs.emplace_back(w, kf);
      kf->AddConnection(this, w);
    }
  }
  if (pairs.empty()) {
    pairs.emplace_back(max_weight, best);
    best->AddConnection(this, max_weight);
  }
  // Drop stale edges to keyframes no longer sharing enough points.
  for (auto& [kf, w] : std::map<KeyFrame*, int, ById>(connected_weights_)) {
    bool kept = false;
    for (auto& pr : pairs) kept = kept || pr.second == kf;
    if (!kept) {
      kf->EraseConnection(this);
      connected_weights_.erase(kf);
    }
  }
  for (auto& [w, kf] : pairs) connected_weights_[kf] = w;
  UpdateBestCovisibles();
  if (first_connection_ && map_->origin() != this) {
    ChangeParent(ordered_connected_.front());
    first_connection_ = false;
  }
}

std::vector<KeyFrame*> KeyFrame::GetBestCovisibles(int n) const {
  const int count = std::min<int>(n, ordered_connected_.size());
  return {ordered_connected_.begin(), ordered_connected_.begin() + count};
}

std::vector<KeyFrame*> KeyFrame::GetCovisiblesByWeight(int min_weight) const {
  std::vector<KeyFrame*> out;
  for (size_t i = 0; i < ordered_connected_.size() && ordered_weights_[i] >= min_weight; ++i) {
    out.push_back(ordered_connected_[i]);
  }
  return out;
}

int KeyFrame::Weight(KeyFrame* kf) const {
  auto it = connected_weights_.find(kf);
  return it == connected_weights_.end() ? 0 : it->second;
}

void KeyFrame::ChangeParent(KeyFrame* parent) {
  if (parent == this) return;
  if (parent_) parent_->EraseChild(this);
  parent_ = parent;
  if (parent_) parent_->children_.insert(this);
}

void KeyFrame::SetBadFlag() {
  if (bad_ || map_->origin() == this) return;
  for (auto& [kf, w] : connected_weights_) kf->EraseConnection(this);
  for (size_t i = 0; i < map_points_.size(); ++i) {
    MapPoint* p = map_points_[i];
    if (p && !p->bad()) p->EraseObservation(this);
    map_points_[i] = nullptr;
  }
  connected_weights_.clear();
  ordered_connected_.clear();
  ordered_weights_.clear();

  // Re-attach children to the best-connected candidate parent (docs/tracking.md).
  std::set<KeyFrame*, ById> candidates;
  if (parent_) candidates.insert(parent_);
  while (!children_.empty()) {
    int best_w = -1;
    KeyFrame* best_child = nullptr;
    KeyFrame* best_parent = nullptr;
    for (KeyFrame* child : children_) {
      if (child->bad()) continue;
      for (KeyFrame* cand : child->GetCovisibles()) {
        if (candidates.count(cand) == 0) continue;
        const int w = child->Weight(cand);
        if (w > best_w) {
          best_w = w;
          best_child = child;
          best_parent = cand;
        }
      }
    }
    if (best_child == nullptr) break;
    best_child->ChangeParent(best_parent);
    candidates.insert(best_child);
    children_.erase(best_child);
  }
  for (KeyFrame* child : std::set<KeyFrame*, ById>(children_)) child->ChangeParent(parent_);
  children_.clear();
  if (parent_) {
    parent_->EraseChild(this);
    cam_from_parent_ = cam_from_world_ * parent_->world_from_cam();
  }
  bad_ = true;
  map_->EraseKeyFrame(this);
}

double KeyFrame::ComputeSceneMedianDepth(int q) const {
  std::vector<double> depths;
  depths.reserve(map_points_.size());
  const PointDepth depth_of(cam_from_world_);
  for (const MapPoint* p : map_points_) {
    if (const std::optional<double> z = depth_of(p)) depths.push_back(*z);
  }
  if (depths.empty()) return -1.0;
  const size_t k = (depths.size() - 1) / q;
  std::nth_element(depths.begin(), depths.begin() + k, depths.end());
  return depths[k];
}

std::optional<KeyFrame::DepthRange> KeyFrame::ComputeSceneDepthRange() const {
  const PointDepth depth_of(cam_from_world_);
  std::optional<DepthRange> range;
  for (const MapPoint* p : map_points_) {
    const std::optional<double> z = depth_of(p);
    if (!z || !(*z > 0)) continue;
    if (!range) range = DepthRange{*z, *z};
    range->min_depth = std::min(range->min_depth, *z);
    range->max_depth = std::max(range->max_depth, *z);
  }
  return range;
}

std::vector<std::optional<KeyFrame::DepthRange>> KeyFrame::NeighbourDepthRanges(
    double radius_px, int min_neighbours) const {
  std::vector<std::optional<DepthRange>> ranges(map_points_.size());
  // Depth of each keypoint's good point (0: none or behind), computed once for all the windows.
  const PointDepth depth_of(cam_from_world_);
  std::vector<double> depth(map_points_.size(), 0.0);
  for (size_t i = 0; i < map_points_.size(); ++i) {
    if (const std::optional<double> z = depth_of(map_points_[i])) depth[i] = std::max(0.0, *z);
  }
  // The windows are read from a grid of the keypoints with a depth only, in no order: their
  // minimum, maximum and count do not depend on it.
  std::vector<bool> with_depth(depth.size());
  for (size_t j = 0; j < depth.size(); ++j) with_depth[j] = depth[j] > 0;
  const FeatureGrid mapped = grid.Subset(with_depth);
  std::vector<int> near;
  for (size_t i = 0; i < map_points_.size(); ++i) {
    if (map_points_[i]) continue;
    const cv::Point2f& pt = keypoints_un[i].pt;
    DepthRange range{std::numeric_limits<double>::infinity(), 0.0};
    int n = 0;
    mapped.InAreaUnordered(keypoints_un, pt.x, pt.y, radius_px, &near);
    for (int j : near) {
      range.min_depth = std::min(range.min_depth, depth[j]);
      range.max_depth = std::max(range.max_depth, depth[j]);
      ++n;
    }
    if (n >= min_neighbours && n > 0) ranges[i] = range;
  }
  return ranges;
}

}  // namespace abslam
