// Wires tracking and mapping over one camera (docs/architecture.md). Two
// runners: sequential (deterministic: mapping runs after each keyframe in the tracking
// thread; same input -> same bytes out) and threaded (mapping on its own thread behind a
// bounded keyframe queue with condition variables). Poses world_from_cam in the map frame;
// timestamps ns. Lock policy: slam/map/map.h; the queue's mutex guards only the queue.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "slam/io/sequence.h"
#include "slam/io/settings.h"
#include "slam/io/trajectory_io.h"
#include "slam/loop/loop_closer.h"
#include "slam/mapping/local_mapper.h"
#include "slam/system/mapping_cost_model.h"
#include "slam/tracking/tracker.h"

namespace abslam {

struct SystemOptions {
  TrackingOptions tracking;
  MappingOptions mapping;
  loop::LoopCloserOptions loop;  // Loop.*: closing after local mapping (docs/loop-closing.md)
  bool deterministic = false;
  // Threaded runner: each frame is handed over no earlier than its timestamp after the first
  // frame's, as a live camera delivers them (ORB-SLAM3's example programs pace the same way), so
  // mapping gets the time the camera gives it whatever the machine's speed. Frames that come
  // late are not dropped.
  bool realtime = false;
  int queue_capacity = 4;  // keyframes waiting for mapping (threaded runner)
  // Deterministic runner: how long mapping counts as busy after each keyframe
  // (mapping_cost_model.h); the threaded runner uses the mapper's real state.
  MappingCostOptions mapping_cost;
  void Check() const;
};

// Options for a sequence: nFeatures 1000 (2000 for images 1200 px wide or more), fps from the
// sequence, then the settings file (ORBextractor.*, Camera.fps, Flow.*, Tracking.*, Mapping.*).
// Unknown or out-of-range project keys throw InputError naming the key.
SystemOptions MakeSystemOptions(const Sequence& sequence, const Settings* settings, bool ab_mode);

// Bounded FIFO of keyframes between tracking and mapping. Push blocks while full; Pop blocks
// until an item arrives or the queue is closed. No polling.
class KeyFrameQueue {
 public:
  explicit KeyFrameQueue(size_t capacity) : capacity_(capacity) {}
  void Push(KeyFrame* kf);
  bool Pop(KeyFrame** kf);  // false once closed and drained
  void Close();
  bool Empty() const;

 private:
  size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<KeyFrame*> items_;
  bool closed_ = false;
};

// Relocalisation candidates from place recognition (the loop stage's index) over the keyframes
// of the atlas's active map, the one tracking relocalises in. Keyframes of older maps are found
// by merge detection instead (docs/loop-closing.md).
class PlaceCandidateSource : public KeyFrameCandidateSource {
 public:
  static constexpr int kCandidates = 3;
  explicit PlaceCandidateSource(loop::LoopCloser* closer) : closer_(closer) {}
  std::vector<KeyFrame*> Candidates(const Frame& frame, const Map& map) override;

 private:
  loop::LoopCloser* closer_;
};

class SlamSystem {
 public:
  SlamSystem(const SystemOptions& options, const PinholeCamera& camera);
  ~SlamSystem();
  SlamSystem(const SlamSystem&) = delete;
  SlamSystem& operator=(const SlamSystem&) = delete;

  // One input frame; `image` empty = unreadable (skipped, recorded). Returns its stats row.
  FrameStats ProcessFrame(const std::optional<cv::Mat>& image, int64_t timestamp_ns,
                          bool rgb = false);
  // The threaded runner's pipelining: the frame that follows the next ProcessFrame's, whose ORB
  // extraction then runs on a second thread while that frame is tracked. Ignored by the
  // deterministic runner and for an unusable image.
  void SetNextFrame(const std::optional<cv::Mat>& image, int64_t timestamp_ns, bool rgb = false);
  // Waits for mapping to finish the queued keyframes and stops the mapping thread.
  void Finish();

  // Frames of the map with the most keyframes (ORB-SLAM3's EuRoC saver), world = its first
  // keyframe; the frames of maps merged into it are included, in its frame of reference.
  std::vector<StampedPose> Trajectory() const;
  const std::vector<FrameStats>& stats() const { return stats_; }
  // Per tracked frame: ORB extraction time and the tracking thread's CPU time, in ms.
  const std::vector<double>& extract_ms() const { return extract_ms_; }
  const std::vector<double>& extract_cpu_ms() const { return extract_cpu_ms_; }
  const std::vector<double>& track_cpu_ms() const { return track_cpu_ms_; }
  int NumKeyFrames() const;  // of the trajectory's map
  int NumMapPoints() const;
  // Maps at the end: not reset and not merged into another.
  int NumMaps() const;
  // Loops closed so far (read after Finish in the threaded runner).
  const std::vector<loop::LoopEvent>& loops() const { return closer_.loops(); }
  const std::vector<loop::MergeEvent>& merges() const { return closer_.merges(); }
  const loop::LoopTimings& loop_timings() const { return closer_.timings(); }

 private:
  bool Usable(const std::optional<cv::Mat>& image) const;  // of the calibration's size
  void MappingLoop();
  bool MappingIdle() const;

  SystemOptions options_;
  PinholeCamera camera_;
  Atlas atlas_;
  LocalMapper mapper_;
  loop::LoopCloser closer_;
  PlaceCandidateSource place_candidates_;
  std::unique_ptr<Tracker> tracker_;
  std::vector<FrameStats> stats_;
  std::vector<double> extract_ms_, extract_cpu_ms_, track_cpu_ms_;
  // Threaded runner.
  KeyFrameQueue queue_;
  std::thread mapping_thread_;
  std::atomic<bool> abort_ba_{false};
  std::atomic<bool> mapping_busy_{false};
  bool finished_ = false;
  int64_t current_timestamp_ns_ = 0;
  int merge_loss_reported_ = 0;  // the merge during which a tracking loss was last reported
  MappingCostModel cost_model_;  // deterministic runner
};

using MergeEvent = loop::MergeEvent;

struct RunSummary {
  int frames = 0, tracked = 0, keyframes = 0, map_points = 0, maps = 0;
  std::vector<loop::LoopEvent> loops;
  std::vector<MergeEvent> merges;
  int relocalisations = 0;  // frames found again by relocalisation after a loss
  // Loop-stage timings, medians in ms (0 when the stage did not run).
  double place_query_ms = 0, place_insert_ms = 0, essential_ms = 0, global_ba_ms = 0;
  double track_ms_median = 0, track_ms_p95 = 0, fps = 0, wall_s = 0;
  // Diagnostics beside track_ms: ORB extraction alone, and the tracking thread's CPU time (a
  // one-core figure that holds on a loaded machine).
  double extract_ms_median = 0, track_cpu_ms_median = 0, track_cpu_ms_p95 = 0;
  double extract_cpu_ms_median = 0;  // ORB extraction in the tracking thread's CPU time
  // SystemOptions::realtime: frames handed over more than one frame interval after their
  // timestamp (tracking slower than the camera there).
  int late_frames = 0;
};

// The run's counts as one JSON object (abslam run --summary): frames, tracked, keyframes,
// map_points, maps, loops [{timestamp, keyframe, matched_keyframe}], merges [{timestamp, map,
// into_map}], relocalisations. No timings, so --deterministic runs give the same bytes.
std::string RunSummaryJson(const RunSummary& summary);

// Called after each frame with the frames done and the sequence's frame count.
using FrameProgress = std::function<void(int done, int total)>;

// Runs the whole sequence (images read lazily, one at a time) and returns the summary.
// Fills `trajectory` and `stats` when given; calls `on_frame`, when given, after every frame.
RunSummary RunSequence(const Sequence& sequence, const SystemOptions& options,
                       std::vector<StampedPose>* trajectory, std::vector<FrameStats>* stats,
                       const FrameProgress& on_frame = nullptr);

}  // namespace abslam
