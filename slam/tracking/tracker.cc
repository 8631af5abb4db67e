#include "slam/tracking/tracker.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>

#include "slam/feature/preprocess.h"
#include "slam/match/orb_matcher.h"
#include "slam/tracking/frame_pose.h"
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
  Require(flow_gate_ratio >= 0.0 && flow_gate_ratio <= 1.0,
          "Flow.gateRatio: expected a real in [0, 1], got " + std::to_string(flow_gate_ratio));
  Require(flow_gate_min >= 0,
          "Flow.gateMin: expected an integer >= 0, got " + std::to_string(flow_gate_min));
  Require(flow_max_chain >= 0 && flow_max_chain <= 1000,
          "Flow.maxChain: expected an integer in [0, 1000], got " + std::to_string(flow_max_chain));
  Require(flow_recover_s > 0.0 && flow_recover_s <= 60.0,
          "Flow.recoverSeconds: expected a real in (0, 60] seconds, got " +
              std::to_string(flow_recover_s));
  Require(flow_recover_min_inliers >= 10 && flow_recover_min_inliers <= 1000,
          "Flow.recoverInliers: expected an integer in [10, 1000], got " +
              std::to_string(flow_recover_min_inliers));
  Require(flow_seed_budget >= 0 && flow_seed_budget <= 10000,
          "Flow.seedBudget: expected an integer in [0, 10000], got " +
              std::to_string(flow_seed_budget));
}

Tracker::Tracker(const TrackingOptions& options, const PinholeCamera& camera, Atlas* atlas,
                 std::function<bool()> mapping_idle, std::function<void()> interrupt_mapping)
    : options_(options),
      camera_(camera),
      bounds_(ImageBounds::Of(camera)),
      pyramid_(ScalePyramid::Make(options.extractor.n_levels, options.extractor.scale_factor)),
      atlas_(atlas),
      mapping_idle_(std::move(mapping_idle)),
      interrupt_mapping_(std::move(interrupt_mapping)) {
  options_.Check();
  extractor_ = std::make_unique<OrbExtractor>(options_.extractor);
  OrbExtractorOptions init_options = options_.extractor;
  init_options.n_features *= options_.init_feature_factor;
  init_extractor_ = std::make_unique<OrbExtractor>(init_options);
  if (options_.flow_enabled) {
    flow_ = std::make_unique<FlowMatcher>(options_.flow);
    budget_ = std::make_unique<FlowBudget>(options_.flow_budget);
  }
  map_ = atlas_->active() ? atlas_->active() : atlas_->CreateMap();
}

Tracker::~Tracker() = default;

Frame Tracker::MakeFrame(const cv::Mat& grey, int64_t timestamp_ns) {
  const EntityId frames_since_init = next_frame_id_ - init_frame_id_;
  const bool use_init = state_ == TrackState::kNotInitialized ||
                        frames_since_init < static_cast<EntityId>(options_.fps);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  (use_init ? init_extractor_ : extractor_)->Extract(grey, &keypoints, &descriptors);
  return Frame(next_frame_id_++, timestamp_ns, std::move(keypoints), std::move(descriptors),
               camera_, pyramid_, bounds_);
}

void Tracker::StartNewMapIfLost(int64_t timestamp_ns) {
  if (state_ != TrackState::kLost) return;
  {
    std::lock_guard<std::mutex> lock(map_->mutex());
    if (map_->NumKeyFrames() <= 10) {
      spdlog::warn("tracking lost with {} keyframes: map {} reset", map_->NumKeyFrames(),
                   map_->id());
      map_->SetDiscarded();
    } else {
      spdlog::warn("tracking lost: map {} kept, starting a new map", map_->id());
    }
  }
  map_ = atlas_->CreateMap();
  state_ = TrackState::kNotInitialized;
  last_frame_.reset();
  velocity_.reset();
  anchor_.reset();
  reference_kf_ = nullptr;
  local_keyframes_.clear();
  local_points_.clear();
  ResetInitialization();
  if (budget_) budget_->Reset();
  flow_active_ = false;
  flow_calm_ = 0;
  last_orb_matches_ = 0;
  (void)timestamp_ns;
}

TrackOutput Tracker::SkipFrame(int64_t timestamp_ns) {
  TrackOutput out;
  out.map = map_;
  out.state = state_ == TrackState::kNotInitialized ? "init" : "lost";
  records_.push_back({timestamp_ns, map_, nullptr, Rigid3d()});
  // The flow chain and the constant-velocity model span one frame interval: both break here.
  if (flow_) flow_->ResetPrevious();
  velocity_.reset();
  if (budget_) out.flow_budget = budget_->budget();
  return out;
}

TrackOutput Tracker::Track(const cv::Mat& image, int64_t timestamp_ns, bool rgb) {
  StartNewMapIfLost(timestamp_ns);
  const cv::Mat grey = ToGrey(image, rgb);
  const auto t0 = std::chrono::steady_clock::now();
  Frame frame = MakeFrame(grey, timestamp_ns);
  const double extract_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (flow_) flow_->PushFrame(grey);
  TrackOutput out = TrackPrepared(&frame);
  out.extract_ms = extract_ms;
  return out;
}

TrackOutput Tracker::TrackKeypoints(std::vector<cv::KeyPoint> keypoints, cv::Mat descriptors,
                                    int64_t timestamp_ns) {
  StartNewMapIfLost(timestamp_ns);
  if (flow_) flow_->ResetPrevious();
  Frame frame(next_frame_id_++, timestamp_ns, std::move(keypoints), std::move(descriptors), camera_,
              pyramid_, bounds_);
  return TrackPrepared(&frame);
}

TrackOutput Tracker::TrackPrepared(Frame* frame_ptr) {
  Frame& frame = *frame_ptr;
  TrackOutput out;
  out.n_features = frame.N();
  if (budget_) out.flow_budget = budget_->budget();
  std::lock_guard<std::mutex> lock(map_->mutex());
  out.map = map_;
  if (state_ == TrackState::kNotInitialized) {
    Initialize(&frame, &out);
  } else {
    TrackFrame(&frame, &out);
  }
  return out;
}

void Tracker::CheckReplacedInLastFrame() {
  if (!last_frame_) return;
  for (auto& p : last_frame_->map_points) {
    if (p && p->replaced()) p = p->Resolve();
  }
}

void Tracker::UpdateLastFrame() {
  if (!last_frame_ || !last_frame_->reference_kf) return;
  last_frame_->cam_from_world = last_cam_from_ref_ * last_frame_->reference_kf->cam_from_world();
}

int Tracker::DiscardOutliers(Frame* frame) {
  int n_map = 0;
  for (int i = 0; i < frame->N(); ++i) {
    MapPoint* p = frame->map_points[i];
    if (!p) continue;
    if (frame->outlier[i]) {
      frame->map_points[i] = nullptr;
      frame->outlier[i] = false;
      p->track_in_view = false;
      p->last_frame_seen = frame->id;
    } else if (p->NumObservations() > 0) {
      ++n_map;
    }
  }
  return n_map;
}

bool Tracker::TrackReferenceKeyFrame(Frame* frame, TrackOutput* out) {
  if (!reference_kf_ || reference_kf_->bad() || !last_frame_ || !last_frame_->cam_from_world)
    return false;
  std::vector<MapPoint*> matches;
  const int n = OrbMatcher(0.7, true).SearchByDescriptors(reference_kf_, *frame, &matches);
  out->n_orb_matches = std::max(out->n_orb_matches, n);
  if (n < 15) return false;
  frame->map_points = matches;
  std::fill(frame->outlier.begin(), frame->outlier.end(), false);
  frame->cam_from_world = last_frame_->cam_from_world;
  OptimizeFramePose(frame);
  return DiscardOutliers(frame) >= 10;
}

bool Tracker::TrackReferenceKeyFrameOrFlow(Frame* frame, TrackOutput* out) {
  // The first frame after initialisation (or relocalisation) has no velocity. Under shake the
  // descriptor matching against the reference keyframe then finds few points, the local-map
  // step fails and the young map is lost (shaken KITTI at 6 deg lost its first map this way on
  // the frame after initialisation). AB mode keeps ORB-SLAM3's step when it is healthy (the
  // flow gate's minimum of good matches) and otherwise runs the flow path from a zero-motion
  // prior on the untouched frame: KLT needs no prior within its pyramid's reach.
  Frame trial = *frame;
  if (TrackReferenceKeyFrame(&trial, out)) {
    int n_good = 0;
    for (int i = 0; i < trial.N(); ++i) n_good += trial.map_points[i] && !trial.outlier[i];
    if (n_good >= options_.flow_gate_min) {
      *frame = std::move(trial);
      return true;
    }
  }
  velocity_ = Rigid3d();
  const bool ok = TrackWithFlow(frame, out);
  if (ok) flow_active_ = true;
  return ok;
}

int Tracker::MotionModelSearch(Frame* frame, double th) {
  frame->cam_from_world = *velocity_ * *last_frame_->cam_from_world;
  std::fill(frame->map_points.begin(), frame->map_points.end(), nullptr);
  return OrbMatcher(0.9, true).SearchByProjection(frame, *last_frame_, th);
}

bool Tracker::TrackWithMotionModel(Frame* frame, TrackOutput* out) {
  UpdateLastFrame();
  int n = MotionModelSearch(frame, kMotionModelTh);
  if (n < 20) n = MotionModelSearch(frame, 2 * kMotionModelTh);
  out->n_orb_matches = n;
  if (n < 20) return false;
  OptimizeFramePose(frame);
  return DiscardOutliers(frame) >= 10;
}

void Tracker::UpdateLocalKeyFrames(Frame* frame) {
  std::map<KeyFrame*, int, ById> counter;
  for (int i = 0; i < frame->N(); ++i) {
    MapPoint* p = frame->map_points[i];
    if (!p) continue;
    if (p->bad()) {
      frame->map_points[i] = nullptr;
      continue;
    }
    for (auto& [kf, idx] : p->observations()) counter[kf]++;
  }
  if (counter.empty()) return;
  local_keyframes_.clear();
  int max_count = 0;
  KeyFrame* best = nullptr;
  for (auto& [kf, c] : counter) {
    if (kf->bad()) continue;
    if (c > max_count) {
      max_count = c;
      best = kf;
    }
    local_keyframes_.push_back(kf);
    kf->track_reference_for_frame = frame->id;
  }
  const size_t n_first = local_keyframes_.size();
  constexpr size_t kMaxLocalKeyFrames = 80;
  for (size_t k = 0; k < n_first && local_keyframes_.size() < kMaxLocalKeyFrames; ++k) {
    KeyFrame* kf = local_keyframes_[k];
    for (KeyFrame* n : kf->GetBestCovisibles(10)) {
      if (!n->bad() && n->track_reference_for_frame != frame->id) {
        local_keyframes_.push_back(n);
        n->track_reference_for_frame = frame->id;
        break;
      }
    }
    for (KeyFrame* c : kf->children()) {
      if (!c->bad() && c->track_reference_for_frame != frame->id) {
        local_keyframes_.push_back(c);
        c->track_reference_for_frame = frame->id;
        break;
      }
    }
    KeyFrame* parent = kf->parent();
    if (parent && !parent->bad() && parent->track_reference_for_frame != frame->id) {
      local_keyframes_.push_back(parent);
      parent->track_reference_for_frame = frame->id;
    }
  }
  if (best) {
    reference_kf_ = best;
    frame->reference_kf = best;
  }
}

void Tracker::UpdateLocalPoints(Frame* frame) {
  local_points_.clear();
  for (KeyFrame* kf : local_keyframes_) {
    for (MapPoint* p : kf->map_points()) {
      if (!p || p->bad() || p->track_reference_for_frame == frame->id) continue;
      local_points_.push_back(p);
      p->track_reference_for_frame = frame->id;
    }
  }
}

void Tracker::SearchLocalPoints(Frame* frame) {
  for (int i = 0; i < frame->N(); ++i) {
    MapPoint* p = frame->map_points[i];
    if (!p) continue;
    if (p->bad()) {
      frame->map_points[i] = nullptr;
      continue;
    }
    p->IncreaseVisible();
    p->last_frame_seen = frame->id;
    p->track_in_view = false;
  }
  int n_to_match = 0;
  for (MapPoint* p : local_points_) {
    if (p->last_frame_seen == frame->id || p->bad()) continue;
    if (IsInFrustum(*frame, p, 0.5)) {
      p->IncreaseVisible();
      ++n_to_match;
    }
  }
  if (n_to_match == 0) return;
  double th = 1.0;
  if (frame->id < last_reloc_frame_id_ + 2) th = 5.0;
  if (state_ == TrackState::kRecentlyLost || state_ == TrackState::kLost) th = 15.0;
  OrbMatcher(0.8, true).SearchByProjection(frame, local_points_, th);
}

bool Tracker::TrackLocalMap(Frame* frame, TrackOutput* out) {
  UpdateLocalKeyFrames(frame);
  UpdateLocalPoints(frame);
  SearchLocalPoints(frame);
  OptimizeFramePose(frame);
  int inliers = 0;
  for (int i = 0; i < frame->N(); ++i) {
    MapPoint* p = frame->map_points[i];
    if (!p || frame->outlier[i]) continue;
    p->IncreaseFound();
    if (p->NumObservations() > 0) ++inliers;
  }
  last_inliers_ = inliers;
  out->n_inliers = inliers;
  const EntityId max_frames = static_cast<EntityId>(options_.fps);
  if (frame->id < last_reloc_frame_id_ + max_frames && inliers < 50) return false;
  if (state_ == TrackState::kRecentlyLost && inliers > 10) return true;
  return inliers >= 30;
}

bool Tracker::NeedNewKeyFrame(const Frame& frame) const {
  const EntityId max_frames = static_cast<EntityId>(options_.fps);
  const int n_kfs = map_->NumKeyFrames();
  if (frame.id < last_reloc_frame_id_ + max_frames && n_kfs > static_cast<int>(max_frames))
    return false;
  const int min_obs = n_kfs <= 2 ? 2 : 3;
  const int ref_matches = reference_kf_ ? reference_kf_->TrackedMapPoints(min_obs) : 0;
  const bool idle = mapping_idle_ ? mapping_idle_() : true;
  const bool c1a = frame.id >= last_kf_frame_id_ + max_frames;
  const bool c1b = idle;             // mMinFrames = 0
  constexpr double kRefRatio = 0.9;  // mono
  const bool c2 = last_inliers_ < kRefRatio * ref_matches && last_inliers_ > 15;
  if (!((c1a || c1b) && c2)) return false;
  if (idle) return true;
  if (interrupt_mapping_) interrupt_mapping_();  // mono does not queue keyframes
  return false;
}

KeyFrame* Tracker::CreateNewKeyFrame(Frame* frame) {
  KeyFrame* kf = map_->CreateKeyFrame(*frame);
  reference_kf_ = kf;
  frame->reference_kf = kf;
  last_kf_frame_id_ = frame->id;
  return kf;
}

void Tracker::Record(const Frame& frame, bool tracked) {
  FrameRecord r;
  r.timestamp_ns = frame.timestamp_ns;
  r.map = map_;
  if (tracked && frame.cam_from_world && frame.reference_kf) {
    r.reference_kf = frame.reference_kf;
    r.cam_from_ref = *frame.cam_from_world * frame.reference_kf->world_from_cam();
  }
  records_.push_back(r);
}

void Tracker::TrackFrame(Frame* frame, TrackOutput* out) {
  CheckReplacedInLastFrame();
  bool ok = false;
  bool relocalized = false;
  frame->reference_kf = reference_kf_;
  if (state_ == TrackState::kOk) {
    const bool near_reloc = frame->id < last_reloc_frame_id_ + 2;
    if (velocity_ && !near_reloc && last_frame_ && last_frame_->cam_from_world) {
      if (flow_ && flow_->HasPrevious()) {
        ok = TrackWithFlowOnDemand(frame, out);
      } else {
        ok = TrackWithMotionModel(frame, out);
      }
    }
    if (!ok) {
      const bool flow_fallback =
          !velocity_ && flow_ && flow_->HasPrevious() && last_frame_ && last_frame_->cam_from_world;
      ok = flow_fallback ? TrackReferenceKeyFrameOrFlow(frame, out)
                         : TrackReferenceKeyFrame(frame, out);
    }
    if (!ok) {
      state_ = map_->NumKeyFrames() > 10 ? TrackState::kRecentlyLost : TrackState::kLost;
      lost_timestamp_ns_ = frame->timestamp_ns;
    }
  } else if (state_ == TrackState::kRecentlyLost) {
    ok = RecoverFromAnchor(frame, out) || Relocalize(frame, out);
    relocalized = ok;
    if (!ok && frame->timestamp_ns - lost_timestamp_ns_ >
                   static_cast<int64_t>(options_.lost_timeout_s * 1e9)) {
      state_ = TrackState::kLost;
    }
  }
  if (ok) {
    frame->reference_kf = reference_kf_;
    ok = TrackLocalMap(frame, out);
    if (ok) {
      state_ = TrackState::kOk;
    } else if (state_ == TrackState::kOk) {
      // ORB-SLAM3 always goes to RECENTLY_LOST here. A young map (<= 10 keyframes) is reset
      // instead, as after a failed motion-model step: relocalising a 2-keyframe map lost 0.1 s
      // after initialisation cost 3 s of frames (high-speed-bumps-snowy-day --seed 1: completion
      // orb 0.376 -> 0.834, ab 0.334 -> 0.714), while a fresh initialisation takes a few frames.
      state_ = map_->NumKeyFrames() > 10 ? TrackState::kRecentlyLost : TrackState::kLost;
      lost_timestamp_ns_ = frame->timestamp_ns;
    }
  }
  if (!ok) out->n_inliers = 0;
  if (ok && last_frame_ && last_frame_->cam_from_world) {
    velocity_ = *frame->cam_from_world * last_frame_->cam_from_world->Inverse();
  } else {
    velocity_.reset();
  }
  if (ok) {
    last_known_center_ = frame->CameraCenter();
    KeepAnchor(*frame);
    AdvanceSeeds(*frame);
    if (NeedNewKeyFrame(*frame)) {
      KeyFrame* kf = CreateNewKeyFrame(frame);
      LinkAndPlantSeeds(*frame, kf);
      out->new_keyframes.push_back(kf);
    }
    for (int i = 0; i < frame->N(); ++i) {
      if (frame->map_points[i] && frame->outlier[i]) frame->map_points[i] = nullptr;
    }
  } else {
    frame->cam_from_world.reset();
    seeds_.clear();
  }
  out->state = !ok ? "lost" : (relocalized ? "relocalized" : "ok");
  Record(*frame, ok);
  if (ok && frame->reference_kf)
    last_cam_from_ref_ = *frame->cam_from_world * frame->reference_kf->world_from_cam();
  last_frame_ = std::move(*frame);
  if (!ok) last_frame_.reset();
}

}  // namespace abslam
