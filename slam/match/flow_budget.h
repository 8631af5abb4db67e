// The adaptive number of optical-flow points (paper section II): start at nFeatures/2,
// double when a frame's matches fall short, step back towards the start after several
// comfortable frames. Hysteresis keeps it from oscillating. Counts are points per frame.
#pragma once

namespace abslam {

struct FlowBudgetOptions {
  int initial = 500;            // nFeatures / 2
  int min_budget = 100;         // never below this
  int max_budget = 2000;        // never above this (also capped by the points available)
  int shortage_threshold = 50;  // matches below this double the budget for the next frame
  int comfort_margin = 50;      // matches above threshold+margin count as comfortable
  int calm_frames = 5;          // comfortable frames in a row before stepping down
  bool adaptive = true;         // false: a fixed budget of `initial` (ablation)
  void Check() const;           // throws InputError naming "Flow.<key>"
};

class FlowBudget {
 public:
  explicit FlowBudget(const FlowBudgetOptions& options);
  int budget() const { return budget_; }
  // Feeds the number of good matches of the frame just tracked and the number of candidate
  // points that were available; sets the budget for the next frame.
  void Update(int n_matches, int n_available);
  void Reset();

 private:
  FlowBudgetOptions options_;
  int budget_;
  int calm_count_ = 0;
};

}  // namespace abslam
