// Aggregation of repeated runs per input x system (docs/systems.md): the success rate k/N (a run
// succeeds when its outcome is ok or ok_nonzero_exit and it meets the success criterion, by
// default completion >= 0.9 and ATE <= 3 % of the path), the median, min and max of ATE, RPE and
// completion over the successful runs, the median scale, the outcome counts, and the comparison
// with a baseline entry (a drop in success rate and figures beyond tolerance are reported apart).
#pragma once

#include <nlohmann/json.hpp>

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/suite/results.h"

namespace abslam::suite {

constexpr double kSuccessAtePct = 3.0;

// When a run that produced a trajectory counts as a success: completion of at least
// `min_completion` and ATE of at most `max_ate_pct` % of the path. `abslam stress` takes both
// from the command line (--success-completion, --success-ate).
struct SuccessCriterion {
  double min_completion = kMinCompletion;
  double max_ate_pct = kSuccessAtePct;

  // Throws InputError naming the option when a bound is out of range.
  void Check() const;
};

// The outcomes of a run (docs/systems.md).
const std::vector<std::string>& OutcomeNames();

// True when the record is a successful run under `criterion`.
bool IsSuccess(const Record& record, const SuccessCriterion& criterion = {});

struct Spread {
  double median = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

// Exact median (mean of the two middle values for an even count), min and max; NaN values are
// left out, all NaN for an empty list.
Spread SpreadOf(std::vector<double> values);

struct Aggregate {
  std::string scenario, system;
  std::optional<double> amplitude, duration_s;
  std::optional<int> seed;
  int runs = 0, successes = 0;
  Spread ate_m, ate_pct, rpe, completion;  // over the successful runs
  double scale_median = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, int> outcomes;
  std::vector<std::string> job_ids;
  // Against a baseline entry.
  std::vector<std::string> success_reasons, figure_reasons;

  double SuccessRate() const { return runs ? static_cast<double>(successes) / runs : 0.0; }
  bool Regressed() const { return !success_reasons.empty() || !figure_reasons.empty(); }
  // The cell of the paper-shaped table for `value` (a median): "0.150", "0.410 (2/3)", or "x".
  std::string Cell(double value, int precision = 3) const;
};

// One aggregate per (scenario, amplitude, seed, duration, system), in first-appearance order.
std::vector<Aggregate> AggregateRecords(const std::vector<Record>& records,
                                        const SuccessCriterion& criterion = {});

// Compares with the baseline entry of the aggregate's scenario, system and duration (none: no
// reasons). A success rate below the entry's is a success regression; median ATE % or RPE over
// tolerance, or median completion below it, a figure regression. `compare_figures` false leaves
// the figures to the per-run comparison (the built-in modes, one run each).
void CompareAggregate(const Baseline& baseline, bool compare_figures, Aggregate* aggregate);

nlohmann::json AggregateJson(const Aggregate& aggregate);

}  // namespace abslam::suite
