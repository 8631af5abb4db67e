// The flow gate's decision (docs/tracking.md, "the flow gate"), apart from the frames it is
// measured on: ORB's motion-model step is healthy with at least Flow.gateMin projection matches
// and no sudden drop below Flow.gateRatio of the previous frame's; the flow path switches on at
// the first unhealthy step and stays on until ORB alone is calm (healthy and at least
// Flow.calmMin matches) for Flow.calmFrames frames in a row. The band between gateMin and
// calmMin is the hysteresis that keeps a struggling ORB from switching the flow off and on.
#pragma once

#include "slam/tracking/tracking_options.h"

namespace abslam {

class FlowGate {
 public:
  FlowGate(const FlowGateOptions& options, int calm_frames)
      : options_(options), calm_frames_(calm_frames) {}

  // True while the flow path is on.
  bool active() const { return active_; }
  int last_orb_matches() const { return last_orb_matches_; }
  // n_orb_matches: ORB's projection matches on a frame of n_features keypoints.
  bool Healthy(int n_orb_matches, int n_features) const {
    if (n_orb_matches < options_.min) return false;
    // A sudden drop against the previous frame is the signature of a bump or of blur; a change
    // of extractor (5x features during initialisation) is not.
    const bool comparable = last_n_features_ > 0 && n_features <= 2 * last_n_features_ &&
                            last_n_features_ <= 2 * n_features;
    return !comparable || n_orb_matches >= options_.ratio * static_cast<double>(last_orb_matches_);
  }
  bool Calm(int n_orb_matches, int n_features) const {
    return Healthy(n_orb_matches, n_features) && n_orb_matches >= options_.calm_min;
  }
  // ORB's step tracked the frame (the gate was off).
  void OrbTracked(int n_orb_matches, int n_features) { Remember(n_orb_matches, n_features); }
  // ORB's step fell short: the flow path switches on, its calm count from zero.
  void SwitchOn() {
    active_ = true;
    calm_ = 0;
  }
  // The flow path ran on the frame; n_orb_matches: ORB's projection matches within it. Counts
  // the calm frames in a row and switches the flow path off after Flow.calmFrames of them.
  void FlowTracked(int n_orb_matches, int n_features) {
    calm_ = Calm(n_orb_matches, n_features) ? calm_ + 1 : 0;
    if (calm_ >= calm_frames_) active_ = false;
    Remember(n_orb_matches, n_features);
  }
  // The flow path tracked a frame from rest (no motion): it stays on.
  void StayOn() { active_ = true; }
  // A new map: the gate off and no previous frame to compare with (the keypoint count stays, so
  // that a change of extractor is still recognised).
  void Reset() {
    active_ = false;
    calm_ = 0;
    last_orb_matches_ = 0;
  }

 private:
  void Remember(int n_orb_matches, int n_features) {
    last_orb_matches_ = n_orb_matches;
    last_n_features_ = n_features;
  }

  FlowGateOptions options_;
  int calm_frames_;
  bool active_ = false;
  int calm_ = 0;              // calm frames in a row while active
  int last_orb_matches_ = 0;  // ORB projection matches of the previous frame (either path)
  int last_n_features_ = 0;   // keypoints of the previous frame (the init extractor has 5x)
};

}  // namespace abslam
