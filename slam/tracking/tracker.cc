#include "slam/tracking/tracker.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <future>

#include "slam/feature/preprocess.h"
#include "slam/match/orb_matcher.h"
#include "slam/tracking/frame_pose.h"
#include "slam/util/thread_cpu.h"

namespace abslam {

namespace {

constexpr int kYoungMapKeyFrames = 10;  // a lost map with at most this many is reset

}  // namespace

Tracker::Tracker(const TrackingOptions& options, const PinholeCamera& camera, Atlas* atlas,
                 std::function<bool()> mapping_idle, std::function<void()> interrupt_mapping)
    : options_(options),
      camera_(camera),
      bounds_(ImageBounds::Of(camera)),
      pyramid_(ScalePyramid::Make(options.extractor.n_levels, options.extractor.scale_factor)),
      atlas_(atlas),
      mapping_idle_(std::move(mapping_idle)),
      interrupt_mapping_(std::move(interrupt_mapping)),
      relocalizer_(camera, options.seed) {
  options_.Check();
  extractor_ = std::make_unique<OrbExtractor>(options_.extractor);
  OrbExtractorOptions init_options = options_.extractor;
  init_options.n_features *= options_.init_feature_factor;
  init_extractor_ = std::make_unique<OrbExtractor>(init_options);
  if (options_.flow_enabled) {
    flow_ = std::make_unique<FlowMatcher>(options_.flow);
    flow_path_ = std::make_unique<FlowPath>(options_.flow_path, options_.flow_budget, options_.seed,
                                            camera_, flow_.get());
    seeds_ = std::make_unique<FlowSeeds>(options_.seeds, camera_, flow_.get(),
                                         options_.flow_prepare_in_parallel);
    recovery_ = std::make_unique<LostFrameRecovery>(options_.recovery, camera_, flow_.get());
  }
  const Initializer::Shared shared{options_.flow_path.rotation_check, options_.flow_path.flow_only,
                                   options_.flow_budget.max_budget, options_.seed};
  initializer_ = std::make_unique<Initializer>(options_.init, shared, camera_, flow_.get());
  map_ = atlas_->active() ? atlas_->active() : atlas_->CreateMap();
}

Tracker::~Tracker() = default;

OrbExtractor* Tracker::ExtractorFor(EntityId frame_id) const {
  const EntityId frames_since_init = frame_id - init_frame_id_;
  const bool use_init = state_ == TrackState::kNotInitialized ||
                        frames_since_init < static_cast<EntityId>(options_.fps);
  return (use_init ? init_extractor_ : extractor_).get();
}

Frame Tracker::MakeFrame(const cv::Mat& grey, int64_t timestamp_ns, double* extract_ms,
                         double* extract_cpu_ms) {
  OrbExtractor* extractor = ExtractorFor(next_frame_id_);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  if (std::optional<ExtractionAhead::Result> ahead = ahead_.Take(extractor, timestamp_ns)) {
    keypoints = std::move(ahead->keypoints);
    descriptors = std::move(ahead->descriptors);
    *extract_ms = ahead->wall_ms;
    *extract_cpu_ms = ahead->cpu_ms;
    ++frames_extracted_ahead_;
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = ThreadCpuMs();
    extractor->Extract(grey, &keypoints, &descriptors);
    *extract_cpu_ms = ThreadCpuMs() - c0;
    *extract_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  Frame frame(next_frame_id_++, timestamp_ns, std::move(keypoints), std::move(descriptors), camera_,
              pyramid_, bounds_);
  // The next image's extraction overlaps this frame's tracking. The extractor is chosen by the
  // state before this frame is tracked; the next MakeFrame checks the choice.
  if (!next_grey_.empty()) {
    ahead_.Start(ExtractorFor(next_frame_id_), next_grey_, next_timestamp_ns_);
    next_grey_.release();
  }
  return frame;
}

void Tracker::SetNextImage(const cv::Mat& image, int64_t timestamp_ns, bool rgb) {
  next_grey_ = ToGrey(image, rgb);
  next_timestamp_ns_ = timestamp_ns;
}

void Tracker::StartNewMapIfLost() {
  if (state_ != TrackState::kLost) return;
  {
    std::lock_guard<std::mutex> lock(map_->mutex());
    if (map_->NumKeyFrames() <= kYoungMapKeyFrames) {
      spdlog::warn("tracking lost with {} keyframes: map {} reset", map_->NumKeyFrames(),
                   map_->id());
      map_->SetDiscarded();
    } else {
      spdlog::warn("tracking lost: map {} kept, starting a new map", map_->id());
    }
  }
  map_ = atlas_->CreateMap();
  state_ = TrackState::kNotInitialized;
  motion_.Reset();
  if (recovery_) recovery_->Reset();
  reference_kf_ = nullptr;
  local_map_.Clear();
  initializer_->Reset();
  if (flow_path_) flow_path_->Reset();
}

TrackOutput Tracker::SkipFrame(int64_t timestamp_ns) {
  TrackOutput out;
  out.map = map_;
  out.state = state_ == TrackState::kNotInitialized ? FrameOutcome::kInit : FrameOutcome::kLost;
  records_.push_back({timestamp_ns, map_, nullptr, Rigid3d()});
  // The flow chain and the constant-velocity model span one frame interval: both break here.
  if (seeds_) seeds_->Wait();
  if (flow_) flow_->ResetPrevious();
  motion_.ResetMotion();
  if (flow_path_) out.flow_budget = flow_path_->budget();
  return out;
}

TrackOutput Tracker::Track(const cv::Mat& image, int64_t timestamp_ns, bool rgb) {
  StartNewMapIfLost();
  const cv::Mat grey = ToGrey(image, rgb);
  if (seeds_) seeds_->Wait();  // the seeds' KLT of the last frame reads the matcher's images
  if (flow_) flow_->PushFrame(grey);
  // The flow path's image work (pyramids, phase correlation) needs no keypoints: where this frame
  // likely needs it (the flow path or the seeds ran on the last one), it runs beside extraction.
  std::future<void> flow_images;
  if (flow_ && options_.flow_prepare_in_parallel && flow_->HasPrevious() &&
      (flow_path_->Shaken() || (seeds_ && !seeds_->Empty()))) {
    flow_images = std::async(std::launch::async, [this] { flow_->Prepare(); });
  }
  double extract_ms = 0.0, extract_cpu_ms = 0.0;
  Frame frame = MakeFrame(grey, timestamp_ns, &extract_ms, &extract_cpu_ms);
  if (flow_images.valid()) flow_images.get();
  TrackOutput out = TrackPrepared(&frame);
  out.extract_ms = extract_ms;
  out.extract_cpu_ms = extract_cpu_ms;
  return out;
}

TrackOutput Tracker::TrackKeypoints(std::vector<cv::KeyPoint> keypoints, cv::Mat descriptors,
                                    int64_t timestamp_ns) {
  StartNewMapIfLost();
  if (seeds_) seeds_->Wait();
  if (flow_) flow_->ResetPrevious();
  Frame frame(next_frame_id_++, timestamp_ns, std::move(keypoints), std::move(descriptors), camera_,
              pyramid_, bounds_);
  return TrackPrepared(&frame);
}

TrackOutput Tracker::TrackPrepared(Frame* frame) {
  TrackOutput out;
  out.n_features = frame->N();
  if (flow_path_) out.flow_budget = flow_path_->budget();
  const std::unique_lock<std::mutex> lock = map_->LockForTracking();
  out.map = map_;
  if (state_ == TrackState::kNotInitialized) {
    Initialize(frame, &out);
  } else {
    TrackFrame(frame, &out);
  }
  if (older_map_lock_.owns_lock()) older_map_lock_.unlock();
  return out;
}

void Tracker::Initialize(Frame* frame, TrackOutput* out) {
  const Initializer::Result r = initializer_->Step(frame, map_, records_.size(), out);
  if (r.outcome == Initializer::Outcome::kRejected) {
    map_->SetDiscarded();
    map_ = atlas_->CreateMap();
    out->map = map_;
  }
  if (r.outcome != Initializer::Outcome::kInitialised) {
    Record(*frame, false);
    return;
  }
  reference_kf_ = r.second;
  local_map_.Set({r.second, r.first}, r.points);
  last_kf_frame_id_ = frame->id;
  init_frame_id_ = frame->id;
  state_ = TrackState::kOk;
  last_inliers_ = static_cast<int>(r.points.size());
  records_[r.reference_record] = {r.reference_timestamp_ns, map_, r.first, Rigid3d()};
  Record(*frame, true);
  motion_.StartAt(*frame);
  last_known_center_ = frame->CameraCenter();
}

FlowPath::Context Tracker::FlowContext() {
  return {&motion_, &local_map_.points(), map_->NumKeyFrames()};
}

bool Tracker::TrackReferenceKeyFrame(Frame* frame, TrackOutput* out) {
  if (!reference_kf_ || reference_kf_->bad() || !motion_.HasLastPose()) return false;
  std::vector<MapPoint*> matches;
  const int n = OrbMatcher(0.7, true).SearchByDescriptors(reference_kf_, *frame, &matches);
  out->n_orb_matches = std::max(out->n_orb_matches, n);
  if (n < 15) return false;
  frame->map_points = matches;
  std::fill(frame->outlier.begin(), frame->outlier.end(), false);
  frame->cam_from_world = motion_.last()->cam_from_world;
  OptimizeFramePose(frame);
  return DiscardOutliersFromView(frame) >= 10;
}

bool Tracker::TrackReferenceKeyFrameOrFlow(Frame* frame, TrackOutput* out) {
  // Under shake the descriptor matching against the reference keyframe finds few points right
  // after initialisation, the local-map step fails and the young map is lost. AB mode keeps
  // ORB-SLAM3's step when it is healthy (the flow gate's minimum of good matches) and otherwise
  // runs the flow path on the untouched frame.
  Frame trial = *frame;
  if (TrackReferenceKeyFrame(&trial, out)) {
    if (trial.NumTrackedPoints() >= flow_path_->gate_min()) {
      *frame = std::move(trial);
      return true;
    }
  }
  return flow_path_->TrackFromRest(frame, out, FlowContext());
}

bool Tracker::TrackWithMotionModel(Frame* frame, TrackOutput* out) {
  motion_.RefreshLastFrame();
  int n = motion_.Search(frame, MotionModel::kSearchTh);
  if (n < 20) n = motion_.Search(frame, 2 * MotionModel::kSearchTh);
  out->n_orb_matches = n;
  if (n < 20) return false;
  OptimizeFramePose(frame);
  return DiscardOutliersFromView(frame) >= 10;
}

bool Tracker::TrackFromLastFrame(Frame* frame, TrackOutput* out) {
  const bool flow_ready = flow_ && flow_->HasPrevious();
  const bool near_reloc = frame->id < last_reloc_frame_id_ + 2;
  bool ok = false;
  if (motion_.HasMotion() && !near_reloc && motion_.HasLastPose()) {
    ok = flow_ready ? flow_path_->TrackOnDemand(frame, out, FlowContext())
                    : TrackWithMotionModel(frame, out);
  }
  if (ok) return true;
  const bool flow_fallback = !motion_.HasMotion() && flow_ready && motion_.HasLastPose();
  return flow_fallback ? TrackReferenceKeyFrameOrFlow(frame, out)
                       : TrackReferenceKeyFrame(frame, out);
}

bool Tracker::TrackLostFrame(Frame* frame, TrackOutput* out, bool* recovered) {
  *recovered = false;
  if (recovery_ && recovery_->Recover(frame, map_, out)) {
    reference_kf_ = frame->reference_kf;
    *recovered = true;
    return true;
  }
  KeyFrame* kf = relocalizer_.Relocalize(frame, *map_, last_known_center_, out);
  if (!kf) kf = RelocalizeInOlderMap(frame, out);
  if (!kf) return false;
  last_reloc_frame_id_ = frame->id;
  reference_kf_ = kf;
  return true;
}

KeyFrame* Tracker::RelocalizeInOlderMap(Frame* frame, TrackOutput* out) {
  // Older maps, newest first, through place recognition only. Lock order: the active map (held
  // by TrackPrepared), then an older one, as map merging takes them.
  const auto& maps = atlas_->maps();
  for (auto it = maps.rbegin(); it != maps.rend(); ++it) {
    Map* older = it->get();
    if (older == map_ || older->id() > map_->id()) continue;
    std::unique_lock<std::mutex> lock(older->mutex());
    if (older->discarded() || older->NumKeyFrames() <= kYoungMapKeyFrames) continue;
    KeyFrame* kf = relocalizer_.RelocalizeByPlace(frame, *older, out);
    if (!kf) continue;
    // Tracking moves to the older map; the one it leaves is kept as it is.
    spdlog::info("relocalised in map {} (left map {} with {} keyframes)", older->id(), map_->id(),
                 map_->NumKeyFrames());
    map_ = older;
    out->map = older;
    older_map_lock_ = std::move(lock);  // released at the end of TrackPrepared
    motion_.Reset();
    if (recovery_) recovery_->Reset();
    return kf;
  }
  return nullptr;
}

bool Tracker::TrackLocalMap(Frame* frame, TrackOutput* out, bool recovered) {
  double th = 1.0;
  if (frame->id < last_reloc_frame_id_ + 2) th = 5.0;
  if (state_ == TrackState::kRecentlyLost || state_ == TrackState::kLost) th = 15.0;
  const LocalMapSearch::Result r = local_map_.Track(frame, th);
  if (r.reference) reference_kf_ = r.reference;
  last_inliers_ = r.inliers;
  out->n_inliers = r.inliers;
  // ORB-SLAM3 holds the frames that follow a relocalisation to 50 inliers, as its pose may be
  // wrong. A frame recovered from the anchor's prediction continues the anchor's track rather
  // than a relocalisation's, so it is not held to that bar even when a relocalisation came just
  // before the anchor: it passes as a relocalised frame does in RECENTLY_LOST.
  const EntityId max_frames = static_cast<EntityId>(options_.fps);
  const bool after_reloc = frame->id < last_reloc_frame_id_ + max_frames && !recovered;
  if (after_reloc && r.inliers < 50) return false;
  if (state_ == TrackState::kRecentlyLost && r.inliers > 10) return true;
  return r.inliers >= 30;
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
  motion_.ResolveReplacedPoints();
  bool ok = false;
  bool relocalized = false;
  bool recovered = false;
  frame->reference_kf = reference_kf_;
  if (state_ == TrackState::kOk) {
    ok = TrackFromLastFrame(frame, out);
  } else if (state_ == TrackState::kRecentlyLost) {
    ok = relocalized = TrackLostFrame(frame, out, &recovered);
    if (!ok && frame->timestamp_ns - lost_timestamp_ns_ >
                   static_cast<int64_t>(options_.lost_timeout_s * 1e9)) {
      state_ = TrackState::kLost;
    }
  }
  if (ok) {
    frame->reference_kf = reference_kf_;
    ok = TrackLocalMap(frame, out, recovered);
    if (ok) state_ = TrackState::kOk;
  }
  if (!ok && state_ == TrackState::kOk) {
    // ORB-SLAM3 always goes to RECENTLY_LOST here. A young map is reset instead: relocalising a
    // map of a few keyframes lost right after initialisation costs seconds of frames, while a
    // fresh initialisation takes a few frames.
    state_ =
        map_->NumKeyFrames() > kYoungMapKeyFrames ? TrackState::kRecentlyLost : TrackState::kLost;
    lost_timestamp_ns_ = frame->timestamp_ns;
  }
  if (!ok) out->n_inliers = 0;
  motion_.UpdateMotion(*frame, ok);
  if (ok) {
    last_known_center_ = frame->CameraCenter();
    if (recovery_) recovery_->KeepAnchor(*frame, motion_.cur_from_last(), map_);
    if (seeds_) seeds_->Advance(*frame, motion_.last(), map_);
    if (NeedNewKeyFrame(*frame)) {
      KeyFrame* kf = CreateNewKeyFrame(frame);
      if (seeds_) seeds_->LinkAndPlant(*frame, kf, flow_path_->Shaken());
      out->new_keyframes.push_back(kf);
    }
    for (int i = 0; i < frame->N(); ++i) {
      if (frame->map_points[i] && frame->outlier[i]) frame->map_points[i] = nullptr;
    }
  } else {
    frame->cam_from_world.reset();
    if (seeds_) seeds_->Clear();
  }
  out->state =
      !ok ? FrameOutcome::kLost : (relocalized ? FrameOutcome::kRelocalized : FrameOutcome::kOk);
  Record(*frame, ok);
  motion_.SetLast(std::move(*frame), ok);
}

}  // namespace abslam
