#include "slam/map/map_point.h"

#include <algorithm>

#include "slam/map/descriptor.h"
#include "slam/map/keyframe.h"
#include "slam/map/map.h"

namespace abslam {

MapPoint::MapPoint(EntityId id, const Eigen::Vector3d& p_in_world, KeyFrame* reference_kf, Map* map)
    : id_(id),
      first_kf_id_(reference_kf ? reference_kf->id() : 0),
      map_(map),
      p_in_world_(p_in_world),
      reference_kf_(reference_kf) {}

void MapPoint::MoveToMap(Map* map, EntityId id_offset, EntityId kf_id_offset,
                         const Sim3d& new_world_from_old) {
  id_ += id_offset;
  if (first_kf_id_ > 0) first_kf_id_ += kf_id_offset;
  map_ = map;
  p_in_world_ = new_world_from_old * p_in_world_;
  min_distance_ *= new_world_from_old.scale;
  max_distance_ *= new_world_from_old.scale;
  fuse_candidate_for_kf = ba_local_for_kf = 0;
}

void MapPoint::AddObservation(KeyFrame* kf, int index) { observations_[kf] = index; }

bool MapPoint::EraseObservation(KeyFrame* kf) {
  auto it = observations_.find(kf);
  if (it == observations_.end()) return false;
  observations_.erase(it);
  if (reference_kf_ == kf)
    reference_kf_ = observations_.empty() ? nullptr : observations_.begin()->first;
  if (observations_.size() <= 2) {
    SetBadFlag();
    return true;
  }
  return false;
}

int MapPoint::IndexIn(const KeyFrame* kf) const {
  auto it = observations_.find(const_cast<KeyFrame*>(kf));
  return it == observations_.end() ? -1 : it->second;
}

void MapPoint::SetBadFlag() {
  if (bad_) return;
  bad_ = true;
  auto obs = std::move(observations_);
  observations_.clear();
  for (auto& [kf, index] : obs) {
    if (kf->MapPointAt(index) == this) kf->EraseMapPointMatch(index);
  }
  map_->EraseMapPoint(this);
}

void MapPoint::Replace(MapPoint* other) {
  if (other == this || other == nullptr) return;
  auto obs = std::move(observations_);
  observations_.clear();
  bad_ = true;
  replaced_ = other;
  for (auto& [kf, index] : obs) {
    if (!other->IsInKeyFrame(kf)) {
      kf->SetMapPoint(index, other);
      other->AddObservation(kf, index);
    } else if (kf->MapPointAt(index) == this) {
      kf->EraseMapPointMatch(index);
    }
  }
  other->IncreaseFound(n_found_);
  other->IncreaseVisible(n_visible_);
  other->ComputeDistinctiveDescriptor();
  map_->EraseMapPoint(this);
}

MapPoint* MapPoint::Resolve() {
  MapPoint* p = this;
  for (int guard = 0; p && p->bad_ && guard < 64; ++guard) p = p->replaced_;
  return (p && !p->bad_) ? p : nullptr;
}

void MapPoint::ComputeDistinctiveDescriptor() {
  std::vector<const uint8_t*> descs;
  descs.reserve(observations_.size());
  for (auto& [kf, index] : observations_) {
    if (!kf->bad()) descs.push_back(kf->descriptors.ptr<uint8_t>(index));
  }
  if (descs.empty()) return;
  const size_t n = descs.size();
  std::vector<int> dist(n * n, 0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const int d = HammingDistance256(descs[i], descs[j]);
      dist[i * n + j] = d;
      dist[j * n + i] = d;
    }
  }
  int best_median = 1 << 30;
  size_t best = 0;
  std::vector<int> row(n);
  for (size_t i = 0; i < n; ++i) {
    std::copy(dist.begin() + i * n, dist.begin() + (i + 1) * n, row.begin());
    std::nth_element(row.begin(), row.begin() + (n - 1) / 2, row.end());
    const int median = row[(n - 1) / 2];
    if (median < best_median) {
      best_median = median;
      best = i;
    }
  }
  descriptor_ = cv::Mat(1, 32, CV_8U);
  std::memcpy(descriptor_.data, descs[best], 32);
}

void MapPoint::UpdateNormalAndDepth() {
  if (observations_.empty() || reference_kf_ == nullptr) return;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto& [kf, index] : observations_) {
    const Eigen::Vector3d d = p_in_world_ - kf->CameraCenter();
    const double norm = d.norm();
    if (norm > 0) normal += d / norm;
    ++n;
  }
  const int ref_index = IndexIn(reference_kf_);
  if (ref_index < 0) return;
  const double dist = (p_in_world_ - reference_kf_->CameraCenter()).norm();
  const int level = reference_kf_->keypoints_un[ref_index].octave;
  const ScalePyramid& pyr = *reference_kf_->pyramid;
  max_distance_ = dist * pyr.scale[level];
  min_distance_ = max_distance_ / pyr.scale[pyr.n_levels - 1];
  (void)n;
  if (normal.norm() > 0) normal_ = normal.normalized();
}

}  // namespace abslam
