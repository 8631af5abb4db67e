#include "slam/map/map.h"

namespace abslam {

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
