#include "tools/suite/aggregate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "slam/util/error.h"

namespace abslam::suite {
using nlohmann::json;

namespace {

std::optional<double> OptNum(const Record& r, const char* key) {
  if (r.contains(key) && r[key].is_number()) return r[key].get<double>();
  return std::nullopt;
}

json SpreadJson(const Spread& s) {
  return {{"median", NumberOrNull(s.median)},
          {"min", NumberOrNull(s.min)},
          {"max", NumberOrNull(s.max)}};
}

}  // namespace

const std::vector<std::string>& OutcomeNames() {
  static const std::vector<std::string> names = {
      "ok", "ok_nonzero_exit", "no_output", "too_few_poses", "timeout", "crash"};
  return names;
}

void SuccessCriterion::Check() const {
  Require(std::isfinite(min_completion) && min_completion >= 0 && min_completion <= 1,
          "--success-completion: expected a number in [0, 1]");
  Require(std::isfinite(max_ate_pct) && max_ate_pct > 0,
          "--success-ate: expected a number > 0 (ATE in % of the path)");
}

bool IsSuccess(const Record& r, const SuccessCriterion& criterion) {
  const std::string outcome = r.value("outcome", r.contains("error") ? "crash" : "ok");
  if (outcome != "ok" && outcome != "ok_nonzero_exit") return false;
  const double c = RecordNumber(r, "completion"), ate = RecordNumber(r, "ate_pct");
  return c >= criterion.min_completion && ate <= criterion.max_ate_pct;
}

Spread SpreadOf(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

std::string Aggregate::Cell(double value, int precision) const {
  if (successes == 0) return "x";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, value);
  std::string out = buf;
  if (successes < runs) out += " (" + std::to_string(successes) + "/" + std::to_string(runs) + ")";
  return out;
}

std::vector<Aggregate> AggregateRecords(const std::vector<Record>& records,
                                        const SuccessCriterion& criterion) {
  std::vector<Aggregate> out;
  std::vector<std::vector<const Record*>> members;
  for (const auto& r : records) {
    if (!r.is_object() || !r.contains("scenario")) continue;
    Aggregate key;
    key.scenario = r.value("scenario", "");
    key.system = r.value("system", r.value("mode", ""));
    key.amplitude = OptNum(r, "amplitude");
    key.duration_s = OptNum(r, "duration_s");
    if (const auto seed = OptNum(r, "seed")) key.seed = static_cast<int>(*seed);
    auto same = [&](const Aggregate& a) {
      return std::tie(a.scenario, a.system, a.amplitude, a.duration_s, a.seed) ==
             std::tie(key.scenario, key.system, key.amplitude, key.duration_s, key.seed);
    };
    auto it = std::find_if(out.begin(), out.end(), same);
    if (it == out.end()) {
      out.push_back(key);
      members.emplace_back();
      it = out.end() - 1;
    }
    members[static_cast<size_t>(it - out.begin())].push_back(&r);
  }
  for (size_t i = 0; i < out.size(); ++i) {
    Aggregate& a = out[i];
    std::vector<double> ate_m, ate_pct, rpe, completion, scale;
    for (const Record* r : members[i]) {
      ++a.runs;
      a.job_ids.push_back(r->value("job_id", ""));
      ++a.outcomes[r->value("outcome", r->contains("error") ? "crash" : "ok")];
      if (!IsSuccess(*r, criterion)) continue;
      ++a.successes;
      ate_m.push_back(RecordNumber(*r, "ate", "rmse"));
      ate_pct.push_back(RecordNumber(*r, "ate_pct"));
      rpe.push_back(RecordNumber(*r, "rpe_trans", "rmse"));
      completion.push_back(RecordNumber(*r, "completion"));
      scale.push_back(RecordNumber(*r, "scale"));
    }
    a.ate_m = SpreadOf(ate_m);
    a.ate_pct = SpreadOf(ate_pct);
    a.rpe = SpreadOf(rpe);
    a.completion = SpreadOf(completion);
    a.scale_median = SpreadOf(scale).median;
  }
  return out;
}

void CompareAggregate(const Baseline& baseline, bool compare_figures, Aggregate* a) {
  a->success_reasons.clear();
  a->figure_reasons.clear();
  if (a->amplitude) return;
  const BaselineEntry* e = baseline.Find(a->scenario, a->system, a->duration_s);
  if (!e) return;
  char buf[200];
  if (e->success_rate && a->SuccessRate() < *e->success_rate - 1e-9) {
    std::snprintf(buf, sizeof(buf), "success rate %d/%d = %.3f < baseline %.3f", a->successes,
                  a->runs, a->SuccessRate(), *e->success_rate);
    a->success_reasons.push_back(buf);
  }
  if (!compare_figures || a->successes == 0) return;
  const Tolerance tol = e->tolerance.value_or(baseline.default_tolerance);
  if (a->completion.median < e->completion - tol.completion_abs) {
    std::snprintf(buf, sizeof(buf), "median completion %.3f < baseline %.3f - %.3f",
                  a->completion.median, e->completion, tol.completion_abs);
    a->figure_reasons.push_back(buf);
  }
  const double ate_max = e->ate_pct * (1 + tol.ate_pct_rel) + tol.ate_pct_abs;
  if (!(a->ate_pct.median <= ate_max)) {
    std::snprintf(buf, sizeof(buf), "median ATE %.3f %% > %.3f %% (baseline %.3f %%)",
                  a->ate_pct.median, ate_max, e->ate_pct);
    a->figure_reasons.push_back(buf);
  }
  const double rpe_max = e->rpe * (1 + tol.rpe_rel) + tol.rpe_abs;
  if (!(a->rpe.median <= rpe_max)) {
    std::snprintf(buf, sizeof(buf), "median RPE %.4f m > %.4f m (baseline %.4f m)", a->rpe.median,
                  rpe_max, e->rpe);
    a->figure_reasons.push_back(buf);
  }
}

json AggregateJson(const Aggregate& a) {
  json j = {{"scenario", a.scenario}, {"system", a.system}};
  if (a.amplitude) j["amplitude"] = *a.amplitude;
  if (a.seed) j["seed"] = *a.seed;
  if (a.duration_s) j["duration_s"] = *a.duration_s;
  j["runs"] = a.runs;
  j["successes"] = a.successes;
  j["success_rate"] = a.SuccessRate();
  j["ate"] = SpreadJson(a.ate_m);
  j["ate_pct"] = SpreadJson(a.ate_pct);
  j["rpe"] = SpreadJson(a.rpe);
  j["completion"] = SpreadJson(a.completion);
  j["scale_median"] = NumberOrNull(a.scale_median);
  j["outcomes"] = a.outcomes;
  j["job_ids"] = a.job_ids;
  if (a.Regressed()) {
    j["regressed"] = true;
    j["regression_reasons"] = {{"success_rate", a.success_reasons}, {"figures", a.figure_reasons}};
  }
  return j;
}

}  // namespace abslam::suite
