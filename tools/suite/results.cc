#include "tools/suite/results.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

#include "slam/io/trajectory_io.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tools/suite/aggregate.h"

namespace abslam::suite {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The cells of a CSV file by column name, header first; empty when the file cannot be read or a
// row is shorter than the header.
std::optional<std::vector<std::vector<std::string>>> ReadColumns(
    const fs::path& path, const std::vector<std::string>& names) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
      cells.push_back(c);
    }
    if (!line.empty() && line.back() == ',') cells.emplace_back();  // a trailing empty cell
    return cells;
  };
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  const std::vector<std::string> header = split(line);
  std::vector<size_t> index;
  for (const std::string& name : names) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    index.push_back(static_cast<size_t>(it - header.begin()));
  }
  std::vector<std::vector<std::string>> columns(names.size());
  while (std::getline(in, line)) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line);
    for (size_t k = 0; k < index.size(); ++k) {
      if (index[k] >= cells.size()) return std::nullopt;
      columns[k].push_back(cells[index[k]]);
    }
  }
  return columns;
}

// The medians and p95s of a timing sidecar's track_ms and track_cpu_ms over the median of its
// extract_ms and extract_cpu_ms (`cols`, in that order), over the frames that were extracted
// (skipped frames have none). Empty when no frame was.
std::optional<ExtractionRatios> ExtractionRatiosOf(
    const std::vector<std::vector<std::string>>& cols) {
  std::vector<double> v[4];
  for (size_t i = 0; i < cols[0].size(); ++i) {
    double x[4];
    for (int k = 0; k < 4; ++k) x[k] = std::strtod(cols[k][i].c_str(), nullptr);
    if (!(x[2] > 0)) continue;
    for (int k = 0; k < 4; ++k) v[k].push_back(x[k]);
  }
  const double extract = Percentile(v[2], 50), extract_cpu = Percentile(v[3], 50);
  if (!(extract > 0) || !(extract_cpu > 0)) return std::nullopt;
  return ExtractionRatios{Percentile(v[0], 50) / extract, Percentile(v[0], 95) / extract,
                          Percentile(v[1], 50) / extract_cpu, Percentile(v[1], 95) / extract_cpu};
}

}  // namespace

std::optional<TrackStats> ReadStatsCsv(const fs::path& path) {
  auto cols = ReadColumns(path, {"state", "track_ms"});
  if (!cols) return std::nullopt;
  const std::vector<std::string>& state = (*cols)[0];
  std::vector<std::string> ms_cells = (*cols)[1];
  // A --deterministic run leaves track_ms empty and writes its timings to the sidecar.
  const bool empty =
      std::any_of(ms_cells.begin(), ms_cells.end(), [](const std::string& c) { return c.empty(); });
  TrackStats stats;
  if (empty) {
    // One read: with the extraction columns when the sidecar has them, else track_ms alone.
    const fs::path sidecar = TimingSidecarPath(path);
    auto timing =
        ReadColumns(sidecar, {"track_ms", "track_cpu_ms", "extract_ms", "extract_cpu_ms"});
    const bool with_extraction = timing.has_value();
    if (!timing) timing = ReadColumns(sidecar, {"track_ms"});
    if (!timing || (*timing)[0].size() != ms_cells.size()) return std::nullopt;
    ms_cells = (*timing)[0];
    if (with_extraction) stats.x_extract = ExtractionRatiosOf(*timing);
  }
  std::vector<double> ms;
  for (size_t i = 0; i < state.size(); ++i) {
    ++stats.frames;
    ms.push_back(std::strtod(ms_cells[i].c_str(), nullptr));
    if (state[i] == "ok" || state[i] == "relocalized") ++stats.tracked;
  }
  stats.track_ms_median = Percentile(ms, 50);
  stats.track_ms_p95 = Percentile(ms, 95);
  return stats;
}

double RecordNumber(const Record& r, const char* key, const char* sub) {
  const json* v = r.contains(key) ? &r[key] : nullptr;
  if (v && sub) v = v->is_object() && v->contains(sub) ? &(*v)[sub] : nullptr;
  return v && v->is_number() ? v->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (pos - static_cast<double>(lo));
}

namespace {

// Strict JSON access: each helper names the key path on error.
struct Strict {
  std::string file;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(file + ": " + key + ": " + what);
  }
  void OnlyKeys(const json& obj, const std::string& path,
                const std::vector<std::string>& allowed) const {
    if (!obj.is_object()) Fail(path.empty() ? "(top level)" : path, "expected an object");
    for (const auto& [k, v] : obj.items()) {
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        Fail(path.empty() ? k : path + "." + k, "unknown key");
      }
    }
  }
  double Number(const json& obj, const std::string& path, const std::string& key) const {
    const std::string full = path.empty() ? key : path + "." + key;
    if (!obj.contains(key)) Fail(full, "required key missing");
    if (!obj[key].is_number()) Fail(full, "expected a number");
    return obj[key].get<double>();
  }
  std::string String(const json& obj, const std::string& path, const std::string& key) const {
    const std::string full = path + "." + key;
    if (!obj.contains(key)) Fail(full, "required key missing");
    if (!obj[key].is_string()) Fail(full, "expected a string");
    return obj[key].get<std::string>();
  }
  Tolerance ParseTolerance(const json& obj, const std::string& path) const {
    OnlyKeys(obj, path, {"completion_abs", "ate_pct_rel", "ate_pct_abs", "rpe_rel", "rpe_abs"});
    Tolerance t;
    auto opt = [&](const char* key, double* out) {
      if (obj.contains(key)) *out = Number(obj, path, key);
      if (*out < 0) Fail(path + "." + key, "must be >= 0");
    };
    opt("completion_abs", &t.completion_abs);
    opt("ate_pct_rel", &t.ate_pct_rel);
    opt("ate_pct_abs", &t.ate_pct_abs);
    opt("rpe_rel", &t.rpe_rel);
    opt("rpe_abs", &t.rpe_abs);
    return t;
  }
};

json ToleranceJson(const Tolerance& t) {
  return {{"completion_abs", t.completion_abs},
          {"ate_pct_rel", t.ate_pct_rel},
          {"ate_pct_abs", t.ate_pct_abs},
          {"rpe_rel", t.rpe_rel},
          {"rpe_abs", t.rpe_abs}};
}

}  // namespace

const BaselineEntry* Baseline::Find(const std::string& scenario, const std::string& mode,
                                    std::optional<double> duration_s) const {
  for (const auto& e : entries) {
    if (e.scenario == scenario && e.mode == mode && e.duration_s == duration_s) return &e;
  }
  return nullptr;
}

Baseline LoadBaseline(const fs::path& path) {
  const Strict s{path.string()};
  json root;
  try {
    root = json::parse(ReadFileToString(path));
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e4002
    throw InputError(path.string() + ": not valid JSON: " + e.what());
  }
  s.OnlyKeys(root, "", {"abslam_baseline", "default_tolerance", "runs"});
  if (!root.contains("abslam_baseline") || root["abslam_baseline"] != 1) {
    s.Fail("abslam_baseline", "expected 1 (format version)");
  }
  Baseline b;
  if (root.contains("default_tolerance")) {
    b.default_tolerance = s.ParseTolerance(root["default_tolerance"], "default_tolerance");
  }
  if (!root.contains("runs") || !root["runs"].is_array()) s.Fail("runs", "expected an array");
  for (size_t i = 0; i < root["runs"].size(); ++i) {
    const json& r = root["runs"][i];
    const std::string p = "runs[" + std::to_string(i) + "]";
    s.OnlyKeys(r, p,
               {"scenario", "mode", "system", "duration_s", "completion", "ate_pct", "rpe",
                "success_rate", "runs", "tolerance"});
    BaselineEntry e;
    e.scenario = s.String(r, p, "scenario");
    if (r.contains("mode") == r.contains("system")) {
      s.Fail(p, "expected one of mode (orb, ab) or system (a system's name)");
    }
    if (r.contains("mode")) {
      e.mode = s.String(r, p, "mode");
      if (e.mode != "orb" && e.mode != "ab") s.Fail(p + ".mode", "expected orb or ab");
    } else {
      e.mode = s.String(r, p, "system");
      if (e.mode.empty()) s.Fail(p + ".system", "expected a system's name");
    }
    if (r.contains("success_rate")) {
      e.success_rate = s.Number(r, p, "success_rate");
      if (*e.success_rate < 0 || *e.success_rate > 1) {
        s.Fail(p + ".success_rate", "expected a fraction from 0 to 1");
      }
    }
    if (r.contains("runs")) {
      const double n = s.Number(r, p, "runs");
      if (n < 1 || n != std::floor(n) || n > 1e6) s.Fail(p + ".runs", "expected a count >= 1");
      e.runs = static_cast<int>(n);
    }
    if (r.contains("duration_s")) e.duration_s = s.Number(r, p, "duration_s");
    e.completion = s.Number(r, p, "completion");
    e.ate_pct = s.Number(r, p, "ate_pct");
    e.rpe = s.Number(r, p, "rpe");
    if (r.contains("tolerance")) e.tolerance = s.ParseTolerance(r["tolerance"], p + ".tolerance");
    if (b.Find(e.scenario, e.mode, e.duration_s))
      s.Fail(p, "duplicate entry for " + e.scenario + "/" + e.mode);
    b.entries.push_back(e);
  }
  return b;
}

std::string BaselineToJson(const Baseline& b) {
  json runs = json::array();
  std::vector<BaselineEntry> sorted = b.entries;
  std::sort(sorted.begin(), sorted.end(), [](const auto& x, const auto& y) {
    return std::make_tuple(x.scenario, x.duration_s.value_or(1e18), x.mode) <
           std::make_tuple(y.scenario, y.duration_s.value_or(1e18), y.mode);
  });
  auto round6 = [](double v) { return std::round(v * 1e6) / 1e6; };
  for (const auto& e : sorted) {
    const bool builtin = e.mode == "orb" || e.mode == "ab";
    json r = {{"scenario", e.scenario}, {builtin ? "mode" : "system", e.mode}};
    if (e.duration_s) r["duration_s"] = *e.duration_s;
    r.update(json{{"completion", round6(e.completion)},
                  {"ate_pct", round6(e.ate_pct)},
                  {"rpe", round6(e.rpe)}});
    if (e.success_rate) r["success_rate"] = round6(*e.success_rate);
    if (e.runs != 1) r["runs"] = e.runs;
    if (e.tolerance) r["tolerance"] = ToleranceJson(*e.tolerance);
    runs.push_back(r);
  }
  json root = {{"abslam_baseline", 1},
               {"default_tolerance", ToleranceJson(b.default_tolerance)},
               {"runs", runs}};
  return root.dump(2) + "\n";
}

void UpdateBaseline(const std::vector<Record>& records, Baseline* baseline) {
  auto put = [&](BaselineEntry e) {
    for (auto& old : baseline->entries) {
      if (old.scenario == e.scenario && old.mode == e.mode && old.duration_s == e.duration_s) {
        e.tolerance = old.tolerance;
        old = e;
        return;
      }
    }
    baseline->entries.push_back(e);
  };
  std::vector<Record> plain;
  for (const auto& r : records) {
    if (r.contains("amplitude") || !r.contains("scenario") || !r.contains("mode")) continue;
    plain.push_back(r);
  }
  for (const Aggregate& a : AggregateRecords(plain)) {
    BaselineEntry e;
    e.scenario = a.scenario;
    e.mode = a.system;
    e.duration_s = a.duration_s;
    e.runs = a.runs;
    e.success_rate = a.SuccessRate();
    if (a.runs == 1) {
      // One run: its own figures, also when it failed (completion as it was).
      const Record* r = nullptr;
      for (const auto& p : plain) {
        if (p.value("job_id", "") == a.job_ids.front()) r = &p;
      }
      e.completion = r ? RecordNumber(*r, "completion") : 0.0;
      e.ate_pct = r ? RecordNumber(*r, "ate_pct") : NAN;
      e.rpe = r ? RecordNumber(*r, "rpe_trans", "rmse") : NAN;
    } else {
      e.completion = a.completion.median;
      e.ate_pct = a.ate_pct.median;
      e.rpe = a.rpe.median;
    }
    if (!std::isfinite(e.completion)) e.completion = 0.0;
    // No meaningful error figures (a failed run, no success): large ones, so that the next pass
    // is no figure regression.
    if (!std::isfinite(e.ate_pct)) e.ate_pct = 1e6;
    if (!std::isfinite(e.rpe)) e.rpe = 1e6;
    put(e);
  }
}

void AssignStatus(const Baseline* baseline, Record* record) {
  Record& r = *record;
  const double completion = RecordNumber(r, "completion");
  const bool errored = r.contains("error");
  const bool failed = errored || !std::isfinite(completion) || completion < kMinCompletion;
  r["status"] = failed ? "failed" : "pass";
  r.erase("regression_reasons");
  r.erase("regressed");
  r.erase("baseline");
  // Systems other than the built-in modes are compared as aggregates of their runs
  // (CompareAggregate), not run by run.
  const std::string mode = r.value("mode", "");
  if (!baseline || r.contains("amplitude") || (mode != "orb" && mode != "ab")) return;
  std::optional<double> duration;
  if (r.contains("duration_s") && r["duration_s"].is_number())
    duration = r["duration_s"].get<double>();
  const BaselineEntry* e = baseline->Find(r.value("scenario", ""), r.value("mode", ""), duration);
  if (!e) return;
  const Tolerance tol = e->tolerance.value_or(baseline->default_tolerance);
  r["baseline"] = {{"completion", e->completion}, {"ate_pct", e->ate_pct}, {"rpe", e->rpe}};
  std::vector<std::string> reasons;
  char buf[200];
  const double c = std::isfinite(completion) ? completion : 0.0;
  if (c < e->completion - tol.completion_abs) {
    std::snprintf(buf, sizeof(buf), "completion %.3f < baseline %.3f - %.3f", c, e->completion,
                  tol.completion_abs);
    reasons.push_back(buf);
  }
  const bool base_completed = e->completion >= kMinCompletion;
  if (!failed) {
    const double ate = RecordNumber(r, "ate_pct");
    const double ate_max = e->ate_pct * (1 + tol.ate_pct_rel) + tol.ate_pct_abs;
    if (!(ate <= ate_max)) {
      std::snprintf(buf, sizeof(buf), "ATE %.3f %% > %.3f %% (baseline %.3f %%)", ate, ate_max,
                    e->ate_pct);
      reasons.push_back(buf);
    }
    const double rpe = RecordNumber(r, "rpe_trans", "rmse");
    const double rpe_max = e->rpe * (1 + tol.rpe_rel) + tol.rpe_abs;
    if (!(rpe <= rpe_max)) {
      std::snprintf(buf, sizeof(buf), "RPE %.4f m > %.4f m (baseline %.4f m)", rpe, rpe_max,
                    e->rpe);
      reasons.push_back(buf);
    }
  } else if (base_completed && reasons.empty()) {
    reasons.push_back("failed (" + r.value("error", std::string("completion below 0.9")) +
                      "), baseline completed");
  }
  if (reasons.empty()) return;
  r["regression_reasons"] = reasons;
  r["regressed"] = true;
  if (!failed) r["status"] = "regression";
}

bool IsRegression(const Record& record) { return record.value("regressed", false); }

}  // namespace abslam::suite
