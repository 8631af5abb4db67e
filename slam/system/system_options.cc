// Sequence + settings file -> SystemOptions, with strict validation of the project's own keys.
#include <functional>
#include <map>
#include <string>

#include "slam/system/system.h"
#include "slam/util/error.h"

namespace abslam {

namespace {

int AsInt(const std::string& key, const SettingsValue& v) {
  Require(v.type == SettingsValue::Type::kInt, key + ": expected an integer");
  return v.int_value;
}

double AsReal(const std::string& key, const SettingsValue& v) {
  Require(v.type != SettingsValue::Type::kString, key + ": expected a number");
  return v.type == SettingsValue::Type::kInt ? v.int_value : v.real_value;
}

bool AsBool(const std::string& key, const SettingsValue& v) {
  const int i = AsInt(key, v);
  Require(i == 0 || i == 1, key + ": expected 0 or 1, got " + std::to_string(i));
  return i == 1;
}

using Setter = std::function<void(const std::string&, const SettingsValue&, SystemOptions*)>;

const std::map<std::string, Setter>& ProjectKeys() {
  static const std::map<std::string, Setter> keys = {
      {"Flow.gaussian", [](auto& k, auto& v,
                           SystemOptions* o) { o->tracking.flow.gaussian_enabled = AsBool(k, v); }},
      {"Flow.gaussianKernel",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.gaussian_kernel = AsInt(k, v); }},
      {"Flow.gaussianSigma",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.gaussian_sigma = AsReal(k, v); }},
      {"Flow.window",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.window = AsInt(k, v); }},
      {"Flow.levels",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.pyramid_levels = AsInt(k, v); }},
      {"Flow.maxIterations",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.max_iterations = AsInt(k, v); }},
      {"Flow.epsilon",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.epsilon = AsReal(k, v); }},
      {"Flow.fbThreshold",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.fb_threshold_px = AsReal(k, v); }},
      {"Flow.snapRadius",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.snap_radius_px = AsReal(k, v); }},
      {"Flow.globalShift",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow.global_shift = AsBool(k, v); }},
      {"Flow.shiftTolerance",
       [](auto& k, auto& v, SystemOptions* o) {
         o->tracking.flow_shift_tolerance_px = AsReal(k, v);
       }},
      {"Flow.budget",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_budget.initial = AsInt(k, v); }},
      {"Flow.minBudget",
       [](auto& k, auto& v, SystemOptions* o) {
         o->tracking.flow_budget.min_budget = AsInt(k, v);
       }},
      {"Flow.maxBudget",
       [](auto& k, auto& v, SystemOptions* o) {
         o->tracking.flow_budget.max_budget = AsInt(k, v);
       }},
      {"Flow.shortageThreshold",
       [](auto& k, auto& v, SystemOptions* o) {
         o->tracking.flow_budget.shortage_threshold = AsInt(k, v);
       }},
      {"Flow.comfortMargin",
       [](auto& k, auto& v, SystemOptions* o) {
         o->tracking.flow_budget.comfort_margin = AsInt(k, v);
       }},
      {"Flow.calmFrames",
       [](auto& k, auto& v, SystemOptions* o) {
         o->tracking.flow_budget.calm_frames = AsInt(k, v);
       }},
      {"Flow.adaptive",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_budget.adaptive = AsBool(k, v); }},
      {"Flow.flowOnly",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_only = AsBool(k, v); }},
      {"Flow.localPoints",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_local_points = AsBool(k, v); }},
      {"Flow.recover",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_recover = AsBool(k, v); }},
      {"Flow.recoverSeconds",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_recover_s = AsReal(k, v); }},
      {"Flow.recoverInliers",
       [](auto& k, auto& v, SystemOptions* o) {
         o->tracking.flow_recover_min_inliers = AsInt(k, v);
       }},
      {"Flow.onDemand",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_on_demand = AsBool(k, v); }},
      {"Flow.gateRatio",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_gate_ratio = AsReal(k, v); }},
      {"Flow.gateMin",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_gate_min = AsInt(k, v); }},
      {"Flow.calmMin",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_calm_min = AsInt(k, v); }},
      {"Flow.maxChain",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_max_chain = AsInt(k, v); }},
      {"Flow.rotationCheck",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_rotation_check = AsBool(k, v); }},
      {"Flow.triangulate",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_triangulate = AsBool(k, v); }},
      {"Flow.seedBudget",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_seed_budget = AsInt(k, v); }},
      {"Flow.assistInit",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_init = AsBool(k, v); }},
      {"Flow.initGeometry",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.flow_init_geometry = AsBool(k, v); }},
      {"Tracking.modeledMappingTime",
       [](auto& k, auto& v, SystemOptions* o) { o->modeled_mapping_s = AsReal(k, v); }},
      {"Tracking.seed",
       [](auto& k, auto& v, SystemOptions* o) {
         const int s = AsInt(k, v);
         Require(s >= 0, k + ": expected an integer >= 0");
         o->tracking.seed = static_cast<uint64_t>(s);
       }},
      {"Tracking.lostTimeout",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.lost_timeout_s = AsReal(k, v); }},
      {"Loop.enable", [](auto& k, auto& v, SystemOptions* o) { o->loop.enable = AsBool(k, v); }},
      {"Loop.globalBA",
       [](auto& k, auto& v, SystemOptions* o) { o->loop.global_ba = AsBool(k, v); }},
      {"Loop.minAge",
       [](auto& k, auto& v, SystemOptions* o) { o->loop.min_keyframe_age = AsInt(k, v); }},
      {"Loop.minVotes",
       [](auto& k, auto& v, SystemOptions* o) { o->loop.min_votes = AsInt(k, v); }},
      {"Loop.minInliers",
       [](auto& k, auto& v, SystemOptions* o) { o->loop.min_sim3_inliers = AsInt(k, v); }},
      {"Loop.minProjectionMatches",
       [](auto& k, auto& v, SystemOptions* o) { o->loop.min_projection_matches = AsInt(k, v); }},
      {"Loop.detections",
       [](auto& k, auto& v, SystemOptions* o) { o->loop.required_detections = AsInt(k, v); }},
      {"Tracking.initFeatureFactor",
       [](auto& k, auto& v, SystemOptions* o) { o->tracking.init_feature_factor = AsInt(k, v); }},
  };
  return keys;
}

}  // namespace

void SystemOptions::Check() const {
  tracking.Check();
  mapping.Check();
  loop.Check();
  Require(queue_capacity >= 1, "System.queueCapacity: expected >= 1");
  Require(modeled_mapping_s >= 0, "Tracking.modeledMappingTime: expected a number of seconds >= 0");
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
  if (settings) {
    for (const auto& [key, value] : settings->project_keys) {
      auto it = ProjectKeys().find(key);
      Require(it != ProjectKeys().end(), key + ": unknown key");
      it->second(key, value, &o);
    }
  }
  o.Check();
  return o;
}

}  // namespace abslam
