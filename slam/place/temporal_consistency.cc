// Chains of consistent place detections (temporal_consistency.h).
#include "slam/place/temporal_consistency.h"

#include "slam/util/error.h"

namespace abslam::place {

void TemporalConsistencyOptions::Check() const {
  Require(required >= 1, "temporal consistency: required must be >= 1");
  Require(max_misses >= 0, "temporal consistency: max_misses must be >= 0");
}

TemporalConsistency::TemporalConsistency(const TemporalConsistencyOptions& options)
    : options_(options) {
  options_.Check();
}

void TemporalConsistency::Reset() {
  chain_ = 0;
  misses_ = 0;
}

bool TemporalConsistency::Add(const std::optional<PlaceId>& match) {
  if (!match) {
    if (chain_ > 0 && ++misses_ > options_.max_misses) Reset();
    return false;
  }
  const uint64_t gap = match->keyframe > last_.keyframe ? match->keyframe - last_.keyframe
                                                        : last_.keyframe - match->keyframe;
  const bool consistent = chain_ > 0 && match->map == last_.map && gap <= options_.max_id_gap;
  chain_ = consistent ? chain_ + 1 : 1;
  misses_ = 0;
  last_ = *match;
  if (chain_ >= options_.required) {
    Reset();
    return true;
  }
  return false;
}

}  // namespace abslam::place
