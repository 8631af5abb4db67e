#include "slam/system/settings_keys.h"

#include <spdlog/spdlog.h>

#include <climits>
#include <map>
#include <sstream>

#include "slam/util/error.h"

namespace abslam {

namespace {

constexpr int kNoIntMax = INT_MAX;

// The registry tables: one row per key, one line per row, so that a key's type, member, range
// and doc read (and merge) as one line. A row is
//   .Bool("Ns.key", &O::member, "doc")
//   .Int("Ns.key", &O::member, min, max, "doc"[, "default note"])
//   .Real("Ns.key", &O::member, min, max, "doc"[, "(" | ")" | "()": open ends])
// (slam/io/settings.h); the docs' order is by key, so a row's place in its table is free.
// clang-format off
SettingsRegistry<FlowOptions> FlowMatcherKeys() {
  using O = FlowOptions;
  return SettingsRegistry<O>()
      .Bool("Flow.gaussian", &O::gaussian_enabled, "Gaussian pre-filter of the KLT images")
      .Int("Flow.gaussianKernel", &O::gaussian_kernel, 1, 31, "pre-filter kernel side (odd)")
      .Real("Flow.gaussianSigma", &O::gaussian_sigma, 0.0, 10.0, "pre-filter sigma, pixels", "(")
      .Int("Flow.window", &O::window, 5, 61, "KLT window side in pixels (odd)")
      .Int("Flow.levels", &O::pyramid_levels, 0, 6, "KLT pyramid levels above the base")
      .Int("Flow.maxIterations", &O::max_iterations, 1, 100, "KLT iterations per level")
      .Real("Flow.epsilon", &O::epsilon, 0.0, kNoMax, "KLT convergence threshold", "(")
      .Real("Flow.fbThreshold", &O::fb_threshold_px, 0.0, 10.0, "forward-backward round-trip error limit, pixels", "(")
      .Real("Flow.snapRadius", &O::snap_radius_px, 0.0, 20.0, "a track attaches to an ORB keypoint within this distance, pixels")
      .Bool("Flow.globalShift", &O::global_shift, "phase correlation of whole frames gives the dominant image shift")
      .Real("Flow.globalShiftMinResponse", &O::global_shift_min_response, 0.0, 1.0, "phase correlation peaks below this response give no shift")
      .Bool("Flow.opencvKlt", &O::opencv_klt, "KLT by OpenCV's calcOpticalFlowPyrLK (1) or by the flow path's own, faster kernel (0)")
      .Bool("Flow.backwardSnapped", &O::backward_snapped, "the forward-backward check also for KLT seeds that end on a keypoint with an agreeing descriptor");
}

SettingsRegistry<FlowBudgetOptions> FlowBudgetKeys() {
  using O = FlowBudgetOptions;
  return SettingsRegistry<O>()
      .Int("Flow.budget", &O::initial, 1, kNoIntMax, "flow points tracked per frame at the start", "nFeatures / 2")
      .Int("Flow.minBudget", &O::min_budget, 1, kNoIntMax, "the budget never goes below this", "min(100, Flow.budget)")
      .Int("Flow.maxBudget", &O::max_budget, 1, kNoIntMax, "the budget never goes above this", "max(Flow.budget, nFeatures)")
      .Int("Flow.shortageThreshold", &O::shortage_threshold, 0, kNoIntMax, "good matches below this double the budget for the next frame")
      .Int("Flow.comfortMargin", &O::comfort_margin, 0, kNoIntMax, "matches above shortageThreshold + this count as comfortable")
      .Int("Flow.calmFrames", &O::calm_frames, 1, kNoIntMax, "comfortable (budget) or calm (gate) frames in a row before stepping down")
      .Bool("Flow.adaptive", &O::adaptive, "0: a fixed budget of Flow.budget");
}

SettingsRegistry<FlowGateOptions> FlowGateKeys() {
  using O = FlowGateOptions;
  return SettingsRegistry<O>()
      .Bool("Flow.onDemand", &O::on_demand, "the flow path only while ORB is in trouble (0: always)")
      .Real("Flow.gateRatio", &O::ratio, 0.0, 1.0, "ORB matches below this share of the previous frame's open the gate")
      .Int("Flow.gateMin", &O::min, 0, kNoIntMax, "ORB matches below this open the gate")
      .Int("Flow.calmMin", &O::calm_min, 0, kNoIntMax, "ORB matches that count as calm while the flow path is on");
}

SettingsRegistry<FlowPathOptions> FlowPathKeys() {
  using O = FlowPathOptions;
  return SettingsRegistry<O>()
      .Nest(&O::gate, FlowGateKeys())
      .Bool("Flow.rotationCheck", &O::rotation_check, "orientation histogram check of snapped tracks (also at initialisation)")
      .Bool("Flow.flowOnly", &O::flow_only, "tracks without an ORB keypoint observe at the tracked position")
      .Int("Flow.maxChain", &O::max_chain, 0, 1000, "frames in a row a flow-only observation is tracked on by flow")
      .Bool("Flow.localPoints", &O::local_points, "also track local-map points projected into the last frame")
      .Real("Flow.shiftTolerance", &O::shift_tolerance_px, 0.0, kNoMax, "image shift against the motion model's beyond which the rotation is turned, pixels");
}

SettingsRegistry<FlowSeedOptions> FlowSeedKeys() {
  using O = FlowSeedOptions;
  return SettingsRegistry<O>()
      .Bool("Flow.triangulate", &O::enabled, "KLT tracks from keyframe to keyframe become triangulation correspondences")
      .Int("Flow.seedBudget", &O::budget, 0, 10000, "tracks started per keyframe");
}

SettingsRegistry<InitializerOptions> InitializerKeys() {
  using O = InitializerOptions;
  return SettingsRegistry<O>()
      .Bool("Flow.assistInit", &O::flow_assist, "KLT tracks give two-view matches at initialisation")
      .Bool("Flow.initGeometry", &O::flow_geometry, "the two-view geometry is solved on the live KLT tracks when the matches fail");
}

SettingsRegistry<RecoveryOptions> RecoveryKeys() {
  using O = RecoveryOptions;
  return SettingsRegistry<O>()
      .Bool("Flow.recover", &O::enabled, "a lost frame is searched from the last tracked frame's prediction first")
      .Real("Flow.recoverSeconds", &O::window_s, 0.0, 60.0, "how long after the last tracked frame, seconds", "(")
      .Int("Flow.recoverInliers", &O::min_inliers, 10, 1000, "inliers that accept a recovery");
}

SettingsRegistry<TrackingOptions> TrackingKeys() {
  using O = TrackingOptions;
  return SettingsRegistry<O>()
      .Nest(&O::flow, FlowMatcherKeys())
      .Nest(&O::flow_budget, FlowBudgetKeys())
      .Nest(&O::flow_path, FlowPathKeys())
      .Nest(&O::seeds, FlowSeedKeys())
      .Nest(&O::init, InitializerKeys())
      .Nest(&O::recovery, RecoveryKeys())
      .Int("Tracking.seed", &O::seed, 0, kNoIntMax, "seed of the RANSAC steps (two-view, PnP)")
      .Real("Tracking.lostTimeout", &O::lost_timeout_s, 0.0, kNoMax, "RECENTLY_LOST becomes LOST after this long, seconds", "(")
      .Int("Tracking.initFeatureFactor", &O::init_feature_factor, 1, 10, "features x this during initialisation");
}

SettingsRegistry<MappingOptions> MappingKeys() {
  using O = MappingOptions;
  return SettingsRegistry<O>()
      .Int("Mapping.triangulationNeighbours", &O::triangulation_neighbours, 1, kNoIntMax, "best covisible keyframes searched for new points")
      .Real("Mapping.triangulationRatio", &O::triangulation_ratio, 0.0, 1.0, "triangulation search: best descriptor distance below this share of the second best", "(")
      .Int("Mapping.fuseNeighbours", &O::fuse_neighbours, 1, kNoIntMax, "first-level keyframes whose points are fused")
      .Int("Mapping.fuseSecondNeighbours", &O::fuse_second_neighbours, 0, kNoIntMax, "covisibles of each first-level keyframe also fused")
      .Int("Mapping.baIterations", &O::ba_iterations, 1, kNoIntMax, "local bundle adjustment iterations")
      .Real("Mapping.baFunctionTolerance", &O::ba_function_tolerance, 0.0, 1.0, "local BA stops once a step lowers the cost by less than this share", ")")
      .Real("Mapping.redundancy", &O::redundancy, 0.0, 1.0, "keyframe culling: share of points seen by 3 other keyframes", "(")
      .Int("Mapping.maxCullingChecks", &O::max_culling_checks, 0, kNoIntMax, "covisible keyframes checked by keyframe culling")
      .Bool("Mapping.restrictEpipolarSearch", &O::restrict_epipolar_search, "the triangulation search walks only the plausible epipolar segment")
      .Real("Mapping.sceneNearFactor", &O::scene_near_factor, 0.0, 1.0, "the segment's near end: the keyframe's nearest scene depth x this")
      .Real("Mapping.sceneFarFactor", &O::scene_far_factor, 1.0, kNoMax, "the segment's far end: the keyframe's farthest scene depth x this")
      .Real("Mapping.parallaxDistanceMargin", &O::parallax_distance_margin, 1.0, kNoMax, "widening of the distances at which the parallax check can pass")
      .Real("Mapping.neighbourDepthRadius", &O::neighbour_depth_radius, 0.0, kNoMax, "a keypoint with mapped neighbours this close (px) is searched only near their depths (0: off)")
      .Int("Mapping.neighbourDepthMin", &O::neighbour_depth_min, 1, kNoIntMax, "mapped neighbours that give a keypoint a depth prior")
      .Real("Mapping.neighbourDepthFactor", &O::neighbour_depth_factor, 1.0, kNoMax, "the prior spans the neighbours' depths divided and multiplied by this");
}

SettingsRegistry<loop::LoopCloserOptions> LoopKeys() {
  using O = loop::LoopCloserOptions;
  return SettingsRegistry<O>()
      .Bool("Loop.enable", &O::enable, "loop closing after local mapping (0: off)")
      .Bool("Loop.globalBA", &O::global_ba, "global bundle adjustment after a loop correction")
      .Int("Loop.globalBAIterations", &O::global_ba_iterations, 1, 500, "iterations of that global bundle adjustment")
      .Int("Loop.essentialIterations", &O::essential_iterations, 1, 1000, "iterations of the essential-graph optimisation after a loop or merge")
      .Int("Loop.minAge", &O::min_keyframe_age, 1, kNoIntMax, "loop candidates are at least this many keyframe ids older")
      .Int("Loop.minVotes", &O::min_votes, 1, kNoIntMax, "place-recognition votes a candidate needs before verification")
      .Int("Loop.minInliers", &O::min_sim3_inliers, 10, kNoIntMax, "Sim(3) inliers after refinement")
      .Int("Loop.minProjectionMatches", &O::min_projection_matches, 10, kNoIntMax, "candidate-window points found again in the keyframe through the Sim(3)")
      .Int("Loop.detections", &O::required_detections, 1, 10, "consistent detections before a loop is accepted")
      .Real("Loop.maxCorrection", &O::max_correction, 0.0, 1.0, "largest move of the keyframe by a loop, as a fraction of the path since the match", "(")
      .Bool("Loop.merge", &O::merge, "map merging: an older map found again after a loss is welded into the current one")
      .Int("Loop.mergeBAIterations", &O::merge_ba_iterations, 1, 100, "iterations of the local bundle adjustment on a merge's seam");
}

SettingsRegistry<MappingCostOptions> MappingCostKeys() {
  using O = MappingCostOptions;
  return SettingsRegistry<O>()
      .Real("Tracking.modeledMappingTime", &O::fixed_s, 0.0, kNoMax, "deterministic runner: mapping time charged per frame that hands over keyframes, on top of their work, seconds")
      .Real("Tracking.mappingCostFuse", &O::fuse_candidate_us, 0.0, kNoMax, "deterministic runner: mapping time per point projected by the fusion, microseconds")
      .Real("Tracking.mappingCostBA", &O::ba_observation_us, 0.0, kNoMax, "deterministic runner: mapping time per local BA observation and iteration, microseconds");
}

SettingsRegistry<SystemOptions> MakeSystemKeys() {
  using O = SystemOptions;
  return SettingsRegistry<O>()
      .Nest(&O::tracking, TrackingKeys())
      .Nest(&O::mapping, MappingKeys())
      .Nest(&O::loop, LoopKeys())
      .Nest(&O::mapping_cost, MappingCostKeys())
      .Int("System.queueCapacity", &O::queue_capacity, 1, 1000, "keyframes waiting for mapping (threaded runner)");
}

// clang-format on

// Entries of the registry sorted by key (docs and listings).
std::map<std::string, const SettingsRegistry<SystemOptions>::Entry*> ByKey() {
  std::map<std::string, const SettingsRegistry<SystemOptions>::Entry*> out;
  for (const auto& e : SystemKeys().entries()) out[e.info.key] = &e;
  return out;
}

const char* TypeName(SettingInfo::Type t) {
  switch (t) {
    case SettingInfo::Type::kBool:
      return "bool";
    case SettingInfo::Type::kInt:
      return "int";
    case SettingInfo::Type::kReal:
      return "real";
  }
  return "";
}

}  // namespace

const SettingsRegistry<SystemOptions>& SystemKeys() {
  static const SettingsRegistry<SystemOptions> keys = MakeSystemKeys();
  return keys;
}

void ApplyProjectKeys(const Settings& settings, SystemOptions* options) {
  const SettingsRegistry<SystemOptions>& keys = SystemKeys();
  const std::set<std::string> strict = keys.Namespaces();
  for (const auto& [key, value] : settings.project_keys) {
    if (const auto* entry = keys.Find(key)) {
      keys.Set(*entry, value, options);
      continue;
    }
    if (IsIgnoredOrbSlam3Key(key)) continue;
    const std::string ns = key.substr(0, key.find('.'));
    Require(!strict.count(ns),
            key + ": unknown key (the " + ns + ".* keys are listed in docs/settings.md)");
    spdlog::warn("{}: not a key this project reads: ignored", key);
  }
}

std::string SettingsMarkdown() {
  const SystemOptions defaults;
  std::ostringstream s;
  s << "# Settings keys\n\n"
    << "Generated from the settings registry (slam/system/settings_keys.cc) by\n"
    << "`abslam run --settings-doc > docs/settings.md`; the test `test_slam_settings_keys`\n"
    << "fails when this file is stale. Do not edit it by hand.\n\n"
    << "A settings file (`abslam run --settings FILE`) is an ORB-SLAM3 YAML: the camera\n"
    << "(`Camera1.*` or the legacy `Camera.*`), `Camera.fps`, `Camera.RGB` and `ORBextractor.*`\n"
    << "keys as ORB-SLAM3 reads them, plus the project's own keys below. Every namespace with\n"
    << "a key below is strict: an unknown key in it, a value of the wrong type or out of its\n"
    << "range stops the run with exit code 2 and a message naming the key. `abslam run SEQ\n"
    << "--print-settings [--settings FILE]` prints the resolved values, each marked as read\n"
    << "from the file or a default, and exits. A file of a few override keys may be plain\n"
    << "YAML; the `%YAML:1.0` first line of ORB-SLAM3's files is optional.\n\n"
    << "To add a namespace, give its options struct a registry and nest it into the system's\n"
    << "(see the first comment of slam/system/settings_keys.h), then regenerate this file.\n";
  std::string current_ns;
  for (const auto& [key, e] : ByKey()) {
    const std::string ns = key.substr(0, key.find('.'));
    if (ns != current_ns) {
      current_ns = ns;
      s << "\n## " << ns << ".*\n\n"
        << "| key | type | range | default | meaning |\n"
        << "|---|---|---|---|---|\n";
    }
    const std::string def =
        e->info.default_note.empty() ? e->info.Format(e->get(defaults)) : e->info.default_note;
    s << "| `" << key << "` | " << TypeName(e->info.type) << " | " << e->info.Range() << " | "
      << def << " | " << e->info.doc << " |\n";
  }
  s << "\n## Accepted and ignored\n\n"
    << "ORB-SLAM3 keys this project does not use are accepted and ignored: the namespaces";
  for (const std::string& n : IgnoredOrbSlam3Namespaces()) s << " `" << n << ".*`";
  s << ", and the keys";
  for (const std::string& k : IgnoredOrbSlam3Keys()) s << " `" << k << "`";
  s << ". Keys of any other namespace are ignored with a warning.\n";
  return s.str();
}

std::string ResolvedSettingsText(const SystemOptions& options, const Settings* settings) {
  std::ostringstream s;
  auto mark = [&](bool from_file) { return from_file ? "file" : "default"; };
  const OrbExtractorOptions& x = options.tracking.extractor;
  auto line = [&](const std::string& key, const std::string& value, bool from_file) {
    s << key << std::string(key.size() < 36 ? 36 - key.size() : 1, ' ') << value
      << std::string(value.size() < 12 ? 12 - value.size() : 1, ' ') << mark(from_file) << '\n';
  };
  std::ostringstream fps;
  fps << options.tracking.fps;
  line("Camera.fps", fps.str(), settings && settings->fps);
  line("ORBextractor.nFeatures", std::to_string(x.n_features), settings && settings->n_features);
  std::ostringstream scale;
  scale << x.scale_factor;
  line("ORBextractor.scaleFactor", scale.str(), settings && settings->scale_factor);
  line("ORBextractor.nLevels", std::to_string(x.n_levels), settings && settings->n_levels);
  line("ORBextractor.iniThFAST", std::to_string(x.ini_th_fast), settings && settings->ini_th_fast);
  line("ORBextractor.minThFAST", std::to_string(x.min_th_fast), settings && settings->min_th_fast);
  for (const auto& [key, e] : ByKey()) {
    line(key, e->info.Format(e->get(options)), settings && settings->project_keys.count(key));
  }
  return s.str();
}

}  // namespace abslam
