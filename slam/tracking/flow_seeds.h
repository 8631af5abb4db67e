// Flow.triangulate: while the flow path is active, the keypoints of a new keyframe that have no
// map point are tracked by KLT frame to frame up to the next keyframe, where the tracks that
// end on a keypoint with an agreeing descriptor become KeyFrame::flow_links, correspondences for
// the local mapper to triangulate (besides its epipolar ORB search, whose descriptors blur
// apart under shake).
#pragma once

#include <vector>

#include "slam/map/frame.h"
#include "slam/tracking/tracking_options.h"

namespace abslam {

class FlowMatcher;
class KeyFrame;
class Map;

class FlowSeeds {
 public:
  // flow: the KLT matcher (never nullptr here).
  FlowSeeds(const FlowSeedOptions& options, const PinholeCamera& camera, FlowMatcher* flow);

  // Carries the seeds from `last` (the previous tracked frame) into `frame` (tracked, pose set).
  // Seeds of another map, or not carried to `last`, are dropped.
  void Advance(const Frame& frame, const std::optional<Frame>& last, const Map* map);
  // At a new keyframe: the seeds that end on its keypoints become kf->flow_links, then new seeds
  // start from its keypoints without map points when `shaken` (the flow path is on).
  void LinkAndPlant(const Frame& frame, KeyFrame* kf, bool shaken);
  void Clear() { seeds_.clear(); }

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
  KeyFrame* kf_ = nullptr;
  std::vector<Seed> seeds_;
  EntityId frame_ = 0;
};

}  // namespace abslam
