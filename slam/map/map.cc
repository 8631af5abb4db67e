#include "slam/map/map.h"

#include <thread>

namespace abslam {

std::unique_lock<std::mutex> Map::LockForTracking() const {
  tracking_waits_.fetch_add(1, std::memory_order_acq_rel);
  std::unique_lock<std::mutex> lock(mutex_);
  tracking_waits_.fetch_sub(1, std::memory_order_acq_rel);
  return lock;
}

void Map::YieldToTracking() const {
  if (tracking_waits_.load(std::memory_order_acquire) == 0) return;
  // The caller's lock object keeps owning the mutex: it is released and taken again here,
  // after the waiting tracker has taken it (its count is back to zero only once it holds it).
  mutex_.unlock();
  while (tracking_waits_.load(std::memory_order_acquire) > 0) std::this_thread::yield();
  mutex_.lock();
}

KeyFrame* Map::CreateKeyFrame(const Frame& frame) {
  kf_storage_.push_back(std::make_unique<KeyFrame>(next_kf_id_++, frame, this));
  KeyFrame* kf = kf_storage_.back().get();
  keyframes_.insert(kf);
  if (origin_ == nullptr) origin_ = kf;
  return kf;
}

MapPoint* Map::CreateMapPoint(const Eigen::Vector3d& p_in_world, KeyFrame* reference_kf) {
  point_storage_.push_back(
      std::make_unique<MapPoint>(next_point_id_++, p_in_world, reference_kf, this));
  MapPoint* p = point_storage_.back().get();
  points_.insert(p);
  return p;
}

void Map::Absorb(Map* other, const Sim3d& this_world_from_other) {
  if (other == this || other == nullptr) return;
  const EntityId kf_offset = next_kf_id_ - 1, point_offset = next_point_id_ - 1;
  // Membership is read before the ids change (the sets are ordered by id).
  std::vector<bool> kf_active, point_active;
  for (auto& kf : other->kf_storage_) kf_active.push_back(other->keyframes_.count(kf.get()) > 0);
  for (auto& p : other->point_storage_) point_active.push_back(other->points_.count(p.get()) > 0);
  other->keyframes_.clear();
  other->points_.clear();
  for (size_t i = 0; i < other->kf_storage_.size(); ++i) {
    std::unique_ptr<KeyFrame>& kf = other->kf_storage_[i];
    kf->MoveToMap(this, kf_offset, this_world_from_other);
    if (kf_active[i]) keyframes_.insert(kf.get());
    kf_storage_.push_back(std::move(kf));
  }
  for (size_t i = 0; i < other->point_storage_.size(); ++i) {
    std::unique_ptr<MapPoint>& p = other->point_storage_[i];
    p->MoveToMap(this, point_offset, kf_offset, this_world_from_other);
    if (point_active[i]) points_.insert(p.get());
    point_storage_.push_back(std::move(p));
  }
  next_kf_id_ += other->next_kf_id_ - 1;
  next_point_id_ += other->next_point_id_ - 1;
  other->kf_storage_.clear();
  other->point_storage_.clear();
  other->origin_ = nullptr;
  other->discarded_ = true;
  other->merged_into_ = this;
  other->merged_scale_ = this_world_from_other.scale;
}

Map* Atlas::CreateMap() {
  const int id = static_cast<int>(maps_.size());
  maps_.push_back(std::make_unique<Map>(id));
  return maps_.back().get();
}

Map* Atlas::LargestMap() const {
  Map* best = nullptr;
  for (const auto& m : maps_) {
    if (m->discarded()) continue;
    if (best == nullptr || m->NumKeyFrames() > best->NumKeyFrames()) best = m.get();
  }
  return best;
}

}  // namespace abslam
