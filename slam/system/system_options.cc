// Sequence + settings file -> SystemOptions, the project's keys set through the registry
// (settings_keys.cc).
#include <algorithm>

#include "slam/system/settings_keys.h"
#include "slam/system/system.h"
#include "slam/util/error.h"

namespace abslam {

void SystemOptions::Check() const {
  tracking.Check();
  mapping.Check();
  loop.Check();
  Require(queue_capacity >= 1 && queue_capacity <= 1000, "System.queueCapacity: expected 1..1000");
  Require(!(realtime && deterministic),
          "--realtime: the deterministic runner has no clock to pace (drop --deterministic)");
  mapping_cost.Check();
}

SystemOptions MakeSystemOptions(const Sequence& sequence, const Settings* settings, bool ab_mode) {
  SystemOptions o;
  o.tracking.extractor.n_features = DefaultFeatureCount(sequence.camera.width);
  o.tracking.fps = sequence.fps > 0 ? sequence.fps : 30.0;
  if (settings) {
    settings->ApplyTo(&o.tracking.extractor);
    if (settings->fps && *settings->fps > 0) o.tracking.fps = *settings->fps;
  }
  o.tracking.flow_enabled = ab_mode;
  // Budget defaults follow nFeatures (paper: start at half the ORB count; cap at nFeatures).
  const int n = o.tracking.extractor.n_features;
  o.tracking.flow_budget.initial = std::max(1, n / 2);
  o.tracking.flow_budget.max_budget = std::max(o.tracking.flow_budget.initial, n);
  o.tracking.flow_budget.min_budget =
      std::min(o.tracking.flow_budget.min_budget, o.tracking.flow_budget.initial);
  if (settings) ApplyProjectKeys(*settings, &o);
  o.Check();
  return o;
}

}  // namespace abslam
