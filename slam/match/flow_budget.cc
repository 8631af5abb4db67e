#include "slam/match/flow_budget.h"

#include <algorithm>
#include <string>

#include "slam/util/error.h"

namespace abslam {

void FlowBudgetOptions::Check() const {
  Require(min_budget >= 1,
          "Flow.minBudget: expected an integer >= 1, got " + std::to_string(min_budget));
  Require(initial >= min_budget, "Flow.budget: expected an integer >= Flow.minBudget (" +
                                     std::to_string(min_budget) + "), got " +
                                     std::to_string(initial));
  Require(max_budget >= initial, "Flow.maxBudget: expected an integer >= Flow.budget (" +
                                     std::to_string(initial) + "), got " +
                                     std::to_string(max_budget));
  Require(shortage_threshold >= 0, "Flow.shortageThreshold: expected an integer >= 0");
  Require(comfort_margin >= 0, "Flow.comfortMargin: expected an integer >= 0");
  Require(calm_frames >= 1, "Flow.calmFrames: expected an integer >= 1");
}

FlowBudget::FlowBudget(const FlowBudgetOptions& options)
    : options_(options), budget_(options.initial) {
  options_.Check();
}

void FlowBudget::Reset() {
  budget_ = options_.initial;
  calm_count_ = 0;
}

void FlowBudget::Update(int n_matches, int n_available) {
  if (!options_.adaptive) {
    budget_ = options_.initial;
    return;
  }
  if (n_matches < options_.shortage_threshold) {
    // Short of matches: double at once. The cap also respects the points that exist, but
    // never drops below the starting budget so that a brief dearth does not shrink it.
    const int cap = std::max(options_.initial, std::min(options_.max_budget, n_available));
    budget_ = std::min(cap, std::max(budget_ * 2, options_.min_budget));
    calm_count_ = 0;
    return;
  }
  if (n_matches >= options_.shortage_threshold + options_.comfort_margin) {
    // Comfortable: after calm_frames in a row, halve the excess towards the start (hysteresis:
    // the band between threshold and threshold + margin changes nothing).
    if (++calm_count_ >= options_.calm_frames && budget_ > options_.initial) {
      budget_ = std::max(options_.initial, options_.initial + (budget_ - options_.initial) / 2);
      calm_count_ = 0;
    }
    return;
  }
  calm_count_ = 0;
}

}  // namespace abslam
