// The loop-closing stage, run after local mapping on every keyframe (docs/loop-closing.md):
// place recognition over the keyframes of the map (slam/place), geometric verification by a
// monocular Sim(3) (RANSAC, Ceres refinement, projection check), a chain of consistent
// detections, then the correction: the current keyframe's neighbourhood moved by the loop
// Sim(3), duplicated points fused, the essential graph optimised over Sim(3) vertices and a
// global bundle adjustment. The same detection over older maps of the atlas finds a map lost
// earlier; it is then welded into the keyframe's map (map merging). It also answers tracking's
// relocalisation queries. Takes the keyframe's map mutex itself (slam/map/map.h) and runs in
// the thread that calls it (the mapping thread, or the tracking thread under --deterministic),
// so both runners share one code path.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_map>
#include <vector>

#include "slam/loop/sim3_solver.h"
#include "slam/map/map.h"
#include "slam/place/place_index.h"
#include "slam/place/temporal_consistency.h"

namespace abslam::loop {

struct LoopCloserOptions {
  bool enable = true;          // Loop.enable
  int min_map_keyframes = 12;  // the map needs this many keyframes before detection
  int min_keyframe_age = 12;   // Loop.minAge: candidates at least this many keyframe ids older
  int candidates = 3;          // best places verified per keyframe
  int min_votes = 30;          // Loop.minVotes: a place's votes before it is verified
  int min_matches = 20;        // descriptor matches between the keyframes (ORB-SLAM3: 20)
  int min_sim3_inliers = 25;   // Loop.minInliers: after the Sim(3) refinement
  int min_projection_matches = 100;  // Loop.minProjectionMatches: window points found again
  double projection_radius_px = 8.0;
  double fuse_radius_px = 4.0;  // loop fusion into the corrected neighbourhood
  int required_detections = 3;  // Loop.detections: consistent detections before a loop
  // Loop.maxCorrection: the loop Sim(3) may move the current keyframe by at most this fraction
  // of the keyframe path travelled since the matched keyframe, where a closed loop or merge
  // seam counts as a shortcut (its correction removed the drift across it). Drift grows with
  // the distance travelled; a look-alike place far along the route (repeated facades, tiled
  // road) asks for a jump the size of the path itself, also on a second lap after a loop.
  double max_correction = 0.3;
  int consistency_gap = 10;        // matched keyframe ids within this of the previous match
  int essential_min_weight = 100;  // covisibility edges of the essential graph
  int essential_iterations = 20;
  bool global_ba = true;  // Loop.globalBA
  int global_ba_iterations = 20;
  // The threaded runner's: the global BA solves a copy in a thread of its own and writes it
  // back when done (keyframes and points created meanwhile follow their parents); a new loop
  // or merge interrupts it. Off (deterministic runner): it runs in place.
  bool global_ba_thread = false;
  bool merge = true;             // Loop.merge: weld an older map found again into the current one
  int merge_ba_iterations = 10;  // local BA on the seam of a merge
  place::PlaceIndexOptions index;
  void Check() const;
};

struct LoopEvent {
  int64_t timestamp_ns = 0;
  int map = 0;
  EntityId keyframe = 0, matched_keyframe = 0;
  int inliers = 0, projection_matches = 0;
  double scale = 1.0;  // of the loop Sim(3)
};

// A map merge: map `map` (older, found again) welded into `into_map` (the one tracking grew
// after a loss), whose frame of reference both then share.
struct MergeEvent {
  int64_t timestamp_ns = 0;
  int map = 0, into_map = 0;
  int inliers = 0;
  double scale = 1.0;  // of the weld's similarity
};

struct LoopTimings {
  // query_ms: loop queries (the merge queries, over older maps, in merge_query_ms).
  std::vector<double> query_ms, merge_query_ms, insert_ms, essential_ms, global_ba_ms;
};

class LoopCloser {
 public:
  explicit LoopCloser(const LoopCloserOptions& options = {});
  ~LoopCloser();
  LoopCloser(const LoopCloser&) = delete;
  LoopCloser& operator=(const LoopCloser&) = delete;
  // Joins a global BA still running in its own thread: lets it finish and write back, or with
  // `interrupt` stops it (its result is then dropped). Call with no map mutex held.
  void Finish(bool interrupt = false);

  // One keyframe that local mapping has finished. abort (may be null) interrupts the global BA,
  // which then leaves the map as the essential graph left it. Returns true when a loop closed
  // or a merge welded an older map into the keyframe's map.
  bool ProcessKeyFrame(KeyFrame* kf, const std::atomic<bool>* abort = nullptr);

  // Relocalisation candidates: keyframes of `map` whose places match the descriptors best, best
  // first, at most max_results, each with at least options().min_votes votes. Called by
  // tracking with `map`'s mutex held; safe beside ProcessKeyFrame in another thread (the index
  // has its own mutex, always taken after a map mutex).
  std::vector<KeyFrame*> PlaceCandidates(const cv::Mat& descriptors, const Map& map,
                                         int max_results);

  const std::vector<LoopEvent>& loops() const { return loops_; }
  const std::vector<MergeEvent>& merges() const { return merges_; }
  // 0 while no merge is being welded, else the merge's number in the run (1 for the first);
  // read by the system to report a tracking loss meanwhile, once per merge.
  int merge_under_way() const { return merge_under_way_.load(); }
  const LoopTimings& timings() const { return timings_; }
  const LoopCloserOptions& options() const { return options_; }

 private:
  struct Detection {
    KeyFrame* matched = nullptr;
    Sim3d cur_from_matched;
    int inliers = 0;
    double correction = 0;  // the jump of the current keyframe / the path since `matched`
    std::vector<std::pair<int, MapPoint*>> fused;  // keypoint of the current kf -> loop point
  };
  using PoseTable = std::map<KeyFrame*, Sim3d, ById>;  // cam_from_world per keyframe
  bool Verify(KeyFrame* kf, KeyFrame* candidate, Detection* out) const;
  // The keyframe path from older to kf for the drift bound: along the path travelled, taking
  // the closed loops and merge seams as shortcuts (path_distance.h).
  double PathSince(const KeyFrame* older, const KeyFrame* kf) const;
  // Candidates of `accept`, verified; the best (most Sim(3) inliers), or matched = nullptr.
  // The query's time goes to query_ms. map_lock holds kf's map; it is released during the
  // place query (see BestVerified).
  Detection BestVerified(KeyFrame* kf, const std::function<bool(const place::PlaceId&)>& accept,
                         std::unique_lock<std::mutex>* map_lock, std::vector<double>* query_ms);
  void CorrectLoop(KeyFrame* kf, const Detection& d, const std::atomic<bool>* abort);
  void MergeMaps(KeyFrame* kf, const Detection& d, const std::atomic<bool>* abort);
  static std::vector<KeyFrame*> Window(KeyFrame* kf);  // kf and its 10 best covisibles
  void FuseDuplicates(KeyFrame* kf, const Detection& d,
                      const std::vector<KeyFrame*>& neighbourhood) const;
  // Per point, the keyframe whose motion it follows through the essential graph.
  using PointAnchors = std::map<MapPoint*, KeyFrame*, ById>;
  void SolveEssentialGraph(Map* map, const PoseTable& measured, const PoseTable& start_poses,
                           const std::set<KeyFrame*, ById>& fixed,
                           const std::vector<std::pair<KeyFrame*, KeyFrame*>>& new_links,
                           const PointAnchors& anchors);
  void GlobalBundleAdjustment(Map* map, const PinholeCamera& camera,
                              const std::atomic<bool>* abort);
  void InterruptGlobalBA();
  // False when interrupted (nothing written).
  bool BundleAdjust(Map* map, const PinholeCamera& camera, const std::set<KeyFrame*, ById>* local,
                    int iterations, const std::atomic<bool>* abort) const;

  LoopCloserOptions options_;
  // Guards index_ and places_ (tracking queries them for relocalisation).
  mutable std::mutex index_mutex_;
  place::PlaceIndex index_;
  // Per place: its keyframe and the id of the map that holds it now.
  struct PlaceEntry {
    KeyFrame* kf = nullptr;
    int map = 0;
  };
  std::map<place::PlaceId, PlaceEntry> places_;
  place::TemporalConsistency consistency_, merge_consistency_;
  std::vector<std::pair<KeyFrame*, KeyFrame*>> loop_edges_;
  // Keyframe path travelled when each keyframe reached the stage (camera-centre steps between
  // successive keyframes of one map, in map units), for the drift bound; the last keyframe's
  // map and centre.
  std::unordered_map<const KeyFrame*, double> path_at_;
  double path_travelled_ = 0;
  const Map* path_map_ = nullptr;
  Eigen::Vector3d path_centre_ = Eigen::Vector3d::Zero();
  std::vector<LoopEvent> loops_;
  std::vector<MergeEvent> merges_;
  std::atomic<int> merge_under_way_{0};
  int merges_started_ = 0;
  // Threaded global BA: the running one's stop flag, the threads to join, the timing's guard.
  std::shared_ptr<std::atomic<bool>> gba_stop_;
  std::vector<std::thread> gba_threads_;
  std::mutex gba_timing_mutex_;
  LoopTimings timings_;
};

}  // namespace abslam::loop
