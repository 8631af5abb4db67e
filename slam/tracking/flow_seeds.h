// Flow.triangulate: while the flow path is active, the keypoints of a new keyframe that have no
// map point are tracked by KLT frame to frame up to the next keyframe, where the tracks that
// end on a keypoint with an agreeing descriptor become KeyFrame::flow_links, correspondences for
// the local mapper to triangulate (besides its epipolar ORB search, whose descriptors blur
// apart under shake).
#pragma once

#include <future>
#include <vector>

#include "slam/map/frame.h"
#include "slam/tracking/tracking_options.h"

namespace abslam {

class FlowMatcher;
class KeyFrame;
class Map;

class FlowSeeds {
 public:
  // flow: the KLT matcher (never nullptr here). With `in_parallel`, Advance's KLT runs on a
  // second thread until the next call that needs its result (or Wait); the result is the same.
  FlowSeeds(const FlowSeedOptions& options, const PinholeCamera& camera, FlowMatcher* flow,
            bool in_parallel = false);
  ~FlowSeeds() { Wait(); }
  FlowSeeds(const FlowSeeds&) = delete;
  FlowSeeds& operator=(const FlowSeeds&) = delete;

  // Carries the seeds from `last` (the previous tracked frame) into `frame` (tracked, pose set).
  // Seeds of another map, or not carried to `last`, are dropped. The KLT reads the matcher's
  // current and previous images: the caller calls Wait before it pushes the next frame.
  void Advance(const Frame& frame, const std::optional<Frame>& last, const Map* map);
  // At a new keyframe: the seeds that end on its keypoints become kf->flow_links, then new seeds
  // start from its keypoints without map points when `shaken` (the flow path is on).
  void LinkAndPlant(const Frame& frame, KeyFrame* kf, bool shaken);
  // Blocks until Advance's KLT, if it runs on the second thread, is done.
  void Wait() const;
  void Clear() {
    Wait();
    seeds_.clear();
  }
  bool Empty() const {
    Wait();
    return seeds_.empty();
  }

 private:
  // A keypoint of kf_ and its tracked position (measured pixels) in the frame frame_; snapped =
  // the keypoint of that frame the track ended on, or -1.
  struct Seed {
    int kf_index;
    cv::Point2f uv;
    int snapped;
  };

  FlowSeedOptions options_;
  PinholeCamera camera_;
  FlowMatcher* flow_;
  bool in_parallel_;
  mutable std::future<void> pending_;  // Advance's KLT on the second thread
  KeyFrame* kf_ = nullptr;
  std::vector<Seed> seeds_;
  EntityId frame_ = 0;
};

}  // namespace abslam
