// Stress sweep summary: per amplitude and mode, the completion, the share of runs that hold (the
// success criterion, by default completion >= 0.9 and ATE <= 3 % of the path), median ATE % and
// RPE, the breakdown amplitude of each mode, and an SVG of completion and ATE against amplitude
// (one curve per mode, the criterion's bounds drawn as reference lines).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "tools/suite/aggregate.h"
#include "tools/suite/job.h"
#include "tools/suite/results.h"

namespace abslam::suite {

// Jobs: amplitudes x seeds x systems x repeats for one input. Seeds: the vibration seed of a
// recorded sequence's shaken copies; for a scenario, generate --seed (only when seeds > 1).
std::vector<Job> MakeStressJobs(const SuiteInput& input, const std::vector<double>& amplitudes,
                                const std::vector<SystemSpec>& systems, int seeds,
                                std::optional<double> duration_s, double exposure_ms);

// {"unit": ..., "success": {"min_completion", "max_ate_pct"}, "rows": [{"amplitude": a,
//  "modes": {"orb": {"completion", "runs", "runs_ok", "success_rate", "ate_pct", "rpe",
//  "cpu_x_extract" (the median over the runs of their CPU `x extract` median; built-in runs
//  only), "broken"}}}], "breakdown": {"orb": a | null}, "ab_over_orb": ratio | null}. A run is ok
//  when
// it meets `criterion`; a mode breaks at an amplitude where its mean completion is below the
// criterion's, fewer than half of its runs are ok, or its median ATE is above the criterion's.
nlohmann::json SummarizeStress(const std::vector<Record>& records,
                               const std::vector<double>& amplitudes,
                               const std::vector<std::string>& modes, const std::string& unit,
                               const SuccessCriterion& criterion = {});

// The criterion a stress summary was made with (its "success"), the default when it has none.
SuccessCriterion CriterionOf(const nlohmann::json& summary);

// Two panels (completion, ATE %) against amplitude, one polyline per mode, inline-ready SVG.
std::string StressSvg(const nlohmann::json& summary, const std::vector<std::string>& modes);

}  // namespace abslam::suite
