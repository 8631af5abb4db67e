#include "slam/tracking/tracking_options.h"

#include <string>

#include "slam/util/error.h"

namespace abslam {

void TrackingOptions::Check() const {
  extractor.Check();
  Require(init_feature_factor >= 1 && init_feature_factor <= 10,
          "Tracking.initFeatureFactor: expected an integer in [1, 10]");
  Require(fps > 0 && fps <= 1000, "Camera.fps: expected a value in (0, 1000]");
  Require(lost_timeout_s > 0, "Tracking.lostTimeout: expected a positive number of seconds");
  flow.Check();
  flow_budget.Check();
  const FlowGateOptions& gate = flow_path.gate;
  Require(gate.ratio >= 0.0 && gate.ratio <= 1.0,
          "Flow.gateRatio: expected a real in [0, 1], got " + std::to_string(gate.ratio));
  Require(gate.min >= 0, "Flow.gateMin: expected an integer >= 0, got " + std::to_string(gate.min));
  Require(flow_path.max_chain >= 0 && flow_path.max_chain <= 1000,
          "Flow.maxChain: expected an integer in [0, 1000], got " +
              std::to_string(flow_path.max_chain));
  Require(recovery.window_s > 0.0 && recovery.window_s <= 60.0,
          "Flow.recoverSeconds: expected a real in (0, 60] seconds, got " +
              std::to_string(recovery.window_s));
  Require(recovery.min_inliers >= 10 && recovery.min_inliers <= 1000,
          "Flow.recoverInliers: expected an integer in [10, 1000], got " +
              std::to_string(recovery.min_inliers));
  Require(
      seeds.budget >= 0 && seeds.budget <= 10000,
      "Flow.seedBudget: expected an integer in [0, 10000], got " + std::to_string(seeds.budget));
}

}  // namespace abslam
