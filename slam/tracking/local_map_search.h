// ORB-SLAM3's TrackLocalMap: the local keyframes (those sharing points with the frame, plus
// their best covisible, a child and the parent of each, at most 80), their points, a projection
// search of the points in view, and pose optimisation on all matches. The local points are also
// the FlowPath's extra candidates (Flow.localPoints).
#pragma once

#include <vector>

#include "slam/map/frame.h"

namespace abslam {

class KeyFrame;
class MapPoint;

class LocalMapSearch {
 public:
  struct Result {
    int inliers = 0;                // matches to points with observations after optimisation
    KeyFrame* reference = nullptr;  // the keyframe sharing most points; nullptr = unchanged
  };
  // Updates the local keyframes and points around `frame`'s matches, searches the points in
  // view within `th` pixels (x scale), optimises the pose. frame->reference_kf becomes
  // Result::reference when there is one.
  Result Track(Frame* frame, double th);
  // The local map of a just-initialised map.
  void Set(std::vector<KeyFrame*> keyframes, std::vector<MapPoint*> points);
  void Clear();
  const std::vector<MapPoint*>& points() const { return points_; }

 private:
  KeyFrame* UpdateKeyFrames(Frame* frame);
  void UpdatePoints(const Frame& frame);
  void SearchPoints(Frame* frame, double th);

  std::vector<KeyFrame*> keyframes_;
  std::vector<MapPoint*> points_;
};

}  // namespace abslam
