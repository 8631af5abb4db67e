#include "slam/system/mapping_cost_model.h"

#include <algorithm>
#include <cmath>

#include "slam/util/error.h"

namespace abslam {

void MappingCostOptions::Check() const {
  Require(fixed_s >= 0, "Tracking.modeledMappingTime: expected a number of seconds >= 0");
  Require(fuse_candidate_us >= 0, "Tracking.mappingCostFuse: expected microseconds >= 0");
  Require(ba_observation_us >= 0, "Tracking.mappingCostBA: expected microseconds >= 0");
}

MappingCostModel::MappingCostModel(const MappingCostOptions& options) : options_(options) {
  options_.Check();
}

double MappingCostModel::Cost(const MappingStats& work) const {
  return options_.fixed_s + 1e-6 * (options_.fuse_candidate_us * work.fuse_candidates +
                                    options_.ba_observation_us * work.ba_observation_iterations);
}

void MappingCostModel::Charge(int64_t timestamp_ns, const MappingStats& work) {
  const int64_t start = std::max(timestamp_ns, busy_until_ns_);
  busy_until_ns_ = start + static_cast<int64_t>(std::llround(Cost(work) * 1e9));
}

}  // namespace abslam
