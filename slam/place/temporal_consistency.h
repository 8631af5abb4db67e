// Temporal consistency of place detections: a place is accepted only once `required`
// successive queries each matched a place of the same map whose keyframe id lies within
// `max_id_gap` of the previous match. A revisit walks along the old keyframes in step with
// the new ones; look-alike places (tiled road and facade textures pass a geometric check one
// at a time) match keyframes scattered over the map. This is the role of ORB-SLAM3's three
// consistent detections and of iBoW-LCD's islands.
#pragma once

#include <optional>

#include "slam/place/place_index.h"

namespace abslam::place {

struct TemporalConsistencyOptions {
  int required = 3;
  uint64_t max_id_gap = 4;
  // Queries without a verified match that may pass before the chain is dropped.
  int max_misses = 1;
  void Check() const;
};

class TemporalConsistency {
 public:
  explicit TemporalConsistency(const TemporalConsistencyOptions& options = {});
  // One query's outcome: the verified place, or nullopt. Returns true when the chain reaches
  // `required` consistent detections (the chain then restarts).
  bool Add(const std::optional<PlaceId>& match);
  int chain() const { return chain_; }
  void Reset();

 private:
  TemporalConsistencyOptions options_;
  PlaceId last_;
  int chain_ = 0, misses_ = 0;
};

}  // namespace abslam::place
