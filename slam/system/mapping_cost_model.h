// The deterministic runner's model of a busy local mapper. Mapping runs to completion inside
// the tracking thread there, so ORB-SLAM's "mapping idle" keyframe term (c1b) would hold on
// every frame. Instead each frame that hands keyframes to mapping charges the camera clock with the
// time the mapper would spend on it, from a cost model of the work it did (fusion candidates
// projected, local BA observations times the iterations run); tracking may insert the next keyframe
// once the camera clock passes the end of that charge. The model reads work counts only, never wall
// time, so two runs of the same input stay byte-identical. Unit costs: docs/tracking.md.
#pragma once

#include <cstdint>

#include "slam/mapping/local_mapper.h"

namespace abslam {

struct MappingCostOptions {
  double fixed_s = 0.15;           // charged per frame that hands over keyframes, seconds
  double fuse_candidate_us = 0.0;  // per map point projected by SearchInNeighbors, microseconds
  double ba_observation_us = 0.0;  // per local BA observation and iteration, microseconds
  void Check() const;
};

class MappingCostModel {
 public:
  explicit MappingCostModel(const MappingCostOptions& options = {});

  // The seconds the mapper is charged for one frame's keyframes' work.
  double Cost(const MappingStats& work) const;
  // Keyframes handed to mapping at timestamp_ns: mapping is busy from then (or from the end of
  // the previous charge, if later) for Cost(work).
  void Charge(int64_t timestamp_ns, const MappingStats& work);
  // True when a keyframe would be accepted at timestamp_ns.
  bool Idle(int64_t timestamp_ns) const { return timestamp_ns >= busy_until_ns_; }
  int64_t busy_until_ns() const { return busy_until_ns_; }

 private:
  MappingCostOptions options_;
  int64_t busy_until_ns_ = INT64_MIN;
};

}  // namespace abslam
