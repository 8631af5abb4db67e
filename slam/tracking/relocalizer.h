// Relocalisation without a vocabulary: the frame's descriptors against the map points of
// candidate keyframes, brute-force Hamming with the 0.75 ratio test, PnP RANSAC, then
// ORB-SLAM3's projection-search refinement to 50 inliers. The candidates are first the active
// map's keyframes nearest the last known camera centre (the most recent first when there is
// none); a KeyFrameCandidateSource (place recognition) may add more after them, and finds
// candidates in the older maps of the atlas.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "slam/map/frame.h"
#include "slam/tracking/track_output.h"

namespace abslam {

class KeyFrame;
class Map;

// A source of keyframes of `map` that may show the same place as a frame, best first. The
// Relocalizer tries them after its own nearest keyframes, skipping the ones already tried.
// Called with `map`'s mutex held.
class KeyFrameCandidateSource {
 public:
  virtual ~KeyFrameCandidateSource() = default;
  virtual std::vector<KeyFrame*> Candidates(const Frame& frame, const Map& map) = 0;
};

class Relocalizer {
 public:
  static constexpr int kNearestCandidates = 8;  // nearest keyframes tried per frame

  Relocalizer(const PinholeCamera& camera, uint64_t seed) : camera_(camera), seed_(seed) {}
  // Not owned; nullptr (the default) = the nearest keyframes only.
  void SetCandidateSource(KeyFrameCandidateSource* source) { source_ = source; }

  // The keyframe the frame was relocalised against (frame pose, matches and reference_kf set),
  // or nullptr (frame pose and matches cleared). last_center: the last tracked camera centre in
  // `map`'s frame. out->n_orb_matches: the most descriptor matches of any candidate.
  KeyFrame* Relocalize(Frame* frame, const Map& map,
                       const std::optional<Eigen::Vector3d>& last_center, TrackOutput* out);
  // The candidate source's keyframes of `map` only (an older map of the atlas, where no camera
  // centre is known); nullptr without a source. Called with `map`'s mutex held.
  KeyFrame* RelocalizeByPlace(Frame* frame, const Map& map, TrackOutput* out);

 private:
  std::vector<KeyFrame*> NearestKeyFrames(const Map& map,
                                          const std::optional<Eigen::Vector3d>& last_center) const;
  // One candidate: matches, PnP, refinement; true when the frame reaches 50 inliers.
  bool TryKeyFrame(Frame* frame, KeyFrame* kf, TrackOutput* out) const;

  PinholeCamera camera_;
  uint64_t seed_;
  KeyFrameCandidateSource* source_ = nullptr;
};

}  // namespace abslam
