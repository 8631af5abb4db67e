#include "slam/system/system.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>

#include "slam/util/thread_cpu.h"

namespace abslam {

void KeyFrameQueue::Push(KeyFrame* kf) {
  std::unique_lock<std::mutex> lock(mutex_);
  not_full_.wait(lock, [&] { return items_.size() < capacity_ || closed_; });
  items_.push_back(kf);
  not_empty_.notify_one();
}

bool KeyFrameQueue::Pop(KeyFrame** kf) {
  std::unique_lock<std::mutex> lock(mutex_);
  not_empty_.wait(lock, [&] { return !items_.empty() || closed_; });
  if (items_.empty()) return false;
  *kf = items_.front();
  items_.pop_front();
  not_full_.notify_one();
  return true;
}

void KeyFrameQueue::Close() {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  not_empty_.notify_all();
  not_full_.notify_all();
}

bool KeyFrameQueue::Empty() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return items_.empty();
}

std::vector<KeyFrame*> PlaceCandidateSource::Candidates(const Frame& frame, const Map& map) {
  return closer_->PlaceCandidates(frame.descriptors, map, kCandidates);
}

namespace {

// The threaded runner runs the global BA in a thread of its own; the deterministic one in place.
loop::LoopCloserOptions WithGlobalBaThread(const SystemOptions& options) {
  loop::LoopCloserOptions loop = options.loop;
  loop.global_ba_thread = !options.deterministic;
  return loop;
}

}  // namespace

SlamSystem::SlamSystem(const SystemOptions& options, const PinholeCamera& camera)
    : options_(options),
      camera_(camera),
      mapper_(options.mapping),
      closer_(WithGlobalBaThread(options)),
      place_candidates_(&closer_),
      queue_(options.queue_capacity),
      cost_model_(options.mapping_cost) {
  options_.Check();
  options_.tracking.flow_prepare_in_parallel = !options_.deterministic;
  tracker_ = std::make_unique<Tracker>(
      options_.tracking, camera_, &atlas_, [this] { return MappingIdle(); },
      [this] { abort_ba_ = true; });
  tracker_->SetCandidateSource(&place_candidates_);
  if (!options_.deterministic) mapping_thread_ = std::thread([this] { MappingLoop(); });
}

SlamSystem::~SlamSystem() { Finish(); }

bool SlamSystem::MappingIdle() const {
  if (options_.deterministic) return cost_model_.Idle(current_timestamp_ns_);
  return !mapping_busy_.load() && queue_.Empty();
}

void SlamSystem::MappingLoop() {
  KeyFrame* kf = nullptr;
  while (queue_.Pop(&kf)) {
    mapping_busy_ = true;
    abort_ba_ = false;
    // The figures the deterministic runner's cost model is fitted to; the CPU clock is read
    // only when they are logged.
    const bool log_work = spdlog::should_log(spdlog::level::debug);
    const double c0 = log_work ? ThreadCpuMs() : 0.0;
    const MappingStats work = mapper_.ProcessKeyFrame(kf, &abort_ba_);
    if (log_work) {
      spdlog::debug(
          "mapping keyframe {}: {:.1f} ms CPU, {} fusion candidates, {} BA observation "
          "iterations",
          kf->id(), ThreadCpuMs() - c0, work.fuse_candidates, work.ba_observation_iterations);
    }
    closer_.ProcessKeyFrame(kf, nullptr);
    mapping_busy_ = false;
  }
}

void SlamSystem::Finish() {
  if (finished_) return;
  finished_ = true;
  queue_.Close();
  if (mapping_thread_.joinable()) mapping_thread_.join();
  closer_.Finish();
}

bool SlamSystem::Usable(const std::optional<cv::Mat>& image) const {
  return image && !image->empty() && image->cols == camera_.width && image->rows == camera_.height;
}

void SlamSystem::SetNextFrame(const std::optional<cv::Mat>& image, int64_t timestamp_ns, bool rgb) {
  if (!options_.deterministic && Usable(image)) tracker_->SetNextImage(*image, timestamp_ns, rgb);
}

FrameStats SlamSystem::ProcessFrame(const std::optional<cv::Mat>& image, int64_t timestamp_ns,
                                    bool rgb) {
  TrackOutput out;
  double track_ms = 0.0, track_cpu_ms = 0.0, extract_ms = 0.0, extract_cpu_ms = 0.0;
  const bool usable = Usable(image);
  if (image && !image->empty() && !usable) {
    spdlog::warn("frame {}: image is {}x{}, calibration says {}x{}: skipped", timestamp_ns,
                 image->cols, image->rows, camera_.width, camera_.height);
  }
  current_timestamp_ns_ = timestamp_ns;
  if (usable) {
    const double c0 = ThreadCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    out = tracker_->Track(*image, timestamp_ns, rgb);
    track_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    track_cpu_ms = ThreadCpuMs() - c0;
    track_cpu_ms_.push_back(track_cpu_ms);
    extract_ms = out.extract_ms;
    extract_cpu_ms = out.extract_cpu_ms;
    extract_ms_.push_back(extract_ms);
    extract_cpu_ms_.push_back(extract_cpu_ms);
  } else {
    out = tracker_->SkipFrame(timestamp_ns);
  }
  // A loss while the mapping thread welds a merge is reported once per merge.
  const int merge = closer_.merge_under_way();
  if (out.state == FrameOutcome::kLost && merge != 0 && merge != merge_loss_reported_) {
    spdlog::warn(
        "frame {}: tracking lost while map merge {} is being welded; the merge completes and "
        "tracking relocalises or starts a new map as usual",
        timestamp_ns, merge);
    merge_loss_reported_ = merge;
  }
  // The deterministic runner charges the keyframes one frame hands over (the initial pair, or
  // one keyframe) as one mapping job.
  MappingStats frame_work;
  for (KeyFrame* kf : out.new_keyframes) {
    if (options_.deterministic) {
      frame_work += mapper_.ProcessKeyFrame(kf, nullptr);
      closer_.ProcessKeyFrame(kf, nullptr);
    } else {
      abort_ba_ = true;
      queue_.Push(kf);
    }
  }
  if (options_.deterministic && !out.new_keyframes.empty()) {
    cost_model_.Charge(timestamp_ns, frame_work);
  }
  FrameStats row;
  row.timestamp_ns = timestamp_ns;
  row.state = ToString(out.state);
  row.n_features = out.n_features;
  row.n_orb_matches = out.n_orb_matches;
  row.n_flow_matches = out.n_flow_matches;
  row.n_inliers = out.n_inliers;
  row.flow_budget = out.flow_budget;
  row.track_ms = track_ms;
  row.track_cpu_ms = track_cpu_ms;
  row.extract_ms = extract_ms;
  row.extract_cpu_ms = extract_cpu_ms;
  if (out.map) {
    const std::unique_lock<std::mutex> lock = out.map->LockForTracking();
    row.map_points = out.map->NumMapPoints();
    row.keyframes = out.map->NumKeyFrames();
    row.map_id = out.map->id();
  }
  stats_.push_back(row);
  return row;
}

std::vector<StampedPose> SlamSystem::Trajectory() const {
  std::vector<StampedPose> poses;
  Map* map = atlas_.LargestMap();
  if (!map) return poses;
  std::lock_guard<std::mutex> lock(map->mutex());
  for (const FrameRecord& r : tracker_->records()) {
    if (!r.reference_kf) continue;
    // A frame of a merged map: its offset to the reference keyframe is in that map's units.
    double scale = 1.0;
    const Map* m = r.map;
    for (; m && m->merged_into(); m = m->merged_into()) scale *= m->merged_scale();
    if (m != map) continue;
    Rigid3d cam_from_kf = r.cam_from_ref;
    cam_from_kf.translation *= scale;
    KeyFrame* kf = r.reference_kf;
    for (int guard = 0; kf && kf->bad() && guard < 100000; ++guard) {
      cam_from_kf = cam_from_kf * kf->cam_from_parent();
      kf = kf->parent();
    }
    if (!kf) continue;
    const Rigid3d cam_from_world = cam_from_kf * kf->cam_from_world();
    poses.push_back({r.timestamp_ns, cam_from_world.Inverse()});
  }
  return poses;
}

int SlamSystem::NumKeyFrames() const {
  Map* map = atlas_.LargestMap();
  if (!map) return 0;
  std::lock_guard<std::mutex> lock(map->mutex());
  return map->NumKeyFrames();
}

int SlamSystem::NumMaps() const {
  int n = 0;
  for (const auto& m : atlas_.maps()) {
    std::lock_guard<std::mutex> lock(m->mutex());
    if (!m->discarded() && m->NumKeyFrames() > 0) ++n;
  }
  return n;
}

int SlamSystem::NumMapPoints() const {
  Map* map = atlas_.LargestMap();
  if (!map) return 0;
  std::lock_guard<std::mutex> lock(map->mutex());
  return map->NumMapPoints();
}

namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

}  // namespace

std::string RunSummaryJson(const RunSummary& s) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "{\n  \"frames\": %d,\n  \"tracked\": %d,\n  \"keyframes\": %d,\n"
                "  \"map_points\": %d,\n  \"maps\": %d,\n  \"loops\": [",
                s.frames, s.tracked, s.keyframes, s.map_points, s.maps);
  out += buf;
  for (size_t i = 0; i < s.loops.size(); ++i) {
    const loop::LoopEvent& l = s.loops[i];
    std::snprintf(buf, sizeof buf,
                  "%s\n    {\"timestamp\": %.9f, \"keyframe\": %llu, \"matched_keyframe\": %llu}",
                  i ? "," : "", l.timestamp_ns * 1e-9, static_cast<unsigned long long>(l.keyframe),
                  static_cast<unsigned long long>(l.matched_keyframe));
    out += buf;
  }
  out += s.loops.empty() ? "],\n  \"merges\": [" : "\n  ],\n  \"merges\": [";
  for (size_t i = 0; i < s.merges.size(); ++i) {
    const MergeEvent& m = s.merges[i];
    std::snprintf(buf, sizeof buf, "%s\n    {\"timestamp\": %.9f, \"map\": %d, \"into_map\": %d}",
                  i ? "," : "", m.timestamp_ns * 1e-9, m.map, m.into_map);
    out += buf;
  }
  out += s.merges.empty() ? "]," : "\n  ],";
  std::snprintf(buf, sizeof buf, "\n  \"relocalisations\": %d\n}\n", s.relocalisations);
  out += buf;
  return out;
}

RunSummary RunSequence(const Sequence& sequence, const SystemOptions& options,
                       std::vector<StampedPose>* trajectory, std::vector<FrameStats>* stats,
                       const FrameProgress& on_frame) {
  const auto t0 = std::chrono::steady_clock::now();
  SlamSystem system(options, sequence.camera);
  const int total = static_cast<int>(sequence.frames.size());
  int done = 0;
  // One image ahead: the threaded runner extracts it while the current one is tracked.
  std::optional<cv::Mat> next;
  if (total > 0) next = LoadImage(sequence.frames[0]);
  int late_frames = 0;
  const auto paced_t0 = std::chrono::steady_clock::now();
  // SystemOptions::realtime: when frame i is due on the wall clock, as a live camera delivers it.
  const auto due = [&](int i) {
    return paced_t0 + std::chrono::nanoseconds(sequence.frames[i].timestamp_ns -
                                               sequence.frames[0].timestamp_ns);
  };
  for (int i = 0; i < total; ++i) {
    if (options.realtime) {
      const auto now = std::chrono::steady_clock::now();
      if (now < due(i)) {
        std::this_thread::sleep_until(due(i));
      } else if (i > 0 && now - due(i) > due(i) - due(i - 1)) {
        ++late_frames;
      }
    }
    std::optional<cv::Mat> image;
    image.swap(next);  // next is left empty for the image after this one
    if (i + 1 < total) {
      const SequenceFrame& n = sequence.frames[i + 1];
      next = LoadImage(n);
      // A paced run extracts the next frame ahead only once the camera has delivered it, that
      // is when tracking runs behind; an unpaced run always has it.
      if (!options.realtime || std::chrono::steady_clock::now() >= due(i + 1))
        system.SetNextFrame(next, n.timestamp_ns, sequence.rgb);
    }
    system.ProcessFrame(image, sequence.frames[i].timestamp_ns, sequence.rgb);
    if (on_frame) on_frame(++done, total);
  }
  system.Finish();
  RunSummary s;
  s.late_frames = late_frames;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<double> ms;
  std::string previous_state;
  for (const FrameStats& r : system.stats()) {
    ++s.frames;
    const std::optional<FrameOutcome> outcome = ParseFrameOutcome(r.state);
    if (outcome && IsTracked(*outcome)) ++s.tracked;
    if (outcome == FrameOutcome::kRelocalized && previous_state != r.state) ++s.relocalisations;
    previous_state = r.state;
    if (r.track_ms > 0) ms.push_back(r.track_ms);
  }
  s.track_ms_median = Percentile(ms, 0.5);
  s.track_ms_p95 = Percentile(ms, 0.95);
  s.extract_ms_median = Percentile(system.extract_ms(), 0.5);
  s.extract_cpu_ms_median = Percentile(system.extract_cpu_ms(), 0.5);
  s.track_cpu_ms_median = Percentile(system.track_cpu_ms(), 0.5);
  s.track_cpu_ms_p95 = Percentile(system.track_cpu_ms(), 0.95);
  s.fps = s.wall_s > 0 ? s.frames / s.wall_s : 0.0;
  s.keyframes = system.NumKeyFrames();
  s.map_points = system.NumMapPoints();
  s.maps = system.NumMaps();
  s.loops = system.loops();
  s.merges = system.merges();
  const loop::LoopTimings& lt = system.loop_timings();
  s.place_query_ms = Percentile(lt.query_ms, 0.5);
  s.place_insert_ms = Percentile(lt.insert_ms, 0.5);
  s.essential_ms = Percentile(lt.essential_ms, 0.5);
  s.global_ba_ms = Percentile(lt.global_ba_ms, 0.5);
  if (trajectory) *trajectory = system.Trajectory();
  if (stats) *stats = system.stats();
  return s;
}

}  // namespace abslam
