// Maps the tracker and local mapping build from a synthetic world (tests/slam/tracking's), for
// the loop stage's tests: frames along a camera path, mapping and the loop stage on every
// keyframe, as the deterministic runner does.
#pragma once

#include <functional>
#include <map>
#include <random>
#include <vector>

#include "slam/loop/loop_closer.h"
#include "slam/mapping/local_mapper.h"
#include "slam/tracking/tracker.h"
#include "tests/slam/tracking/synthetic_world.h"

namespace abslam::loop::testing_corridor {

using CamPath = std::function<Rigid3d(int frame)>;  // cam_from_world of frame k

// Tracks frames [first, last) of `path` into a new map of `atlas` and runs mapping and the loop
// stage on each keyframe; frame_of (optional) receives each keyframe's frame index.
inline Map* BuildMap(const testing_world::World& world, const CamPath& path, Atlas* atlas,
                     int first, int last, uint32_t seed, LoopCloser* closer,
                     std::map<const KeyFrame*, int>* frame_of = nullptr) {
  Map* map = atlas->CreateMap();
  TrackingOptions options;
  options.flow_enabled = false;
  options.fps = 10;
  Tracker tracker(
      options, world.camera, atlas, [] { return true; }, [] {});
  LocalMapper mapper;
  std::mt19937 rng(seed);
  for (int k = first; k < last; ++k) {
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    testing_world::Observe(world, path(k), &rng, &kps, &desc, 20.0, 15.0);
    const TrackOutput out = tracker.TrackKeypoints(kps, desc, int64_t(k) * testing_world::kFrameNs);
    for (KeyFrame* kf : out.new_keyframes) {
      if (frame_of) (*frame_of)[kf] = k;
      mapper.ProcessKeyFrame(kf);
      closer->ProcessKeyFrame(kf);
    }
  }
  return map;
}

}  // namespace abslam::loop::testing_corridor
