// Suite result records (docs/systems.md) and the committed baseline (scenarios/baseline.json):
// reading run's STATS.csv and eval's JSON into one record per job, status rules, and the
// regression comparison. Records are nlohmann::json objects (typed reading: record.h); metric units
// as in docs/evaluation.md.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace abslam::suite {

using Record = nlohmann::json;

// A run is `failed` below this completion.
constexpr double kMinCompletion = 0.9;

// track_ms as multiples of the median ORB extraction of the same run, as `abslam run` prints
// them (`x extract`): the per-frame cost beyond the features, in wall and in CPU time.
struct ExtractionRatios {
  double median = 0.0, p95 = 0.0, cpu_median = 0.0, cpu_p95 = 0.0;
};

struct TrackStats {
  int frames = 0;  // rows of STATS.csv = input frames
  double track_ms_median = 0.0;
  double track_ms_p95 = 0.0;
  int tracked = 0;  // rows with state ok or relocalized
  // From a timing sidecar with extraction columns (a --deterministic built-in run).
  std::optional<ExtractionRatios> x_extract;
};

// Reads run's STATS.csv (header with `state` and `track_ms` columns); when its track_ms cells are
// empty (a --deterministic run) the timings come from the sidecar (TimingSidecarPath), and with
// its extraction columns the ratios too. Empty when missing or malformed.
std::optional<TrackStats> ReadStatsCsv(const std::filesystem::path& path);

// The number at record[key] (or record[key][sub]); NaN when missing or not a number.
double RecordNumber(const Record& record, const char* key, const char* sub = nullptr);
// A finite number, or JSON null.
nlohmann::json NumberOrNull(double value);

// Linear-interpolated percentile, p in [0, 100]; NaN for an empty list.
double Percentile(std::vector<double> values, double p);

struct Tolerance {
  double completion_abs = 0.02;  // completion may drop by this much
  double ate_pct_rel = 0.25;     // ATE % may grow by this fraction ...
  double ate_pct_abs = 0.05;     // ... plus this many percent points
  double rpe_rel = 0.25;         // RPE (translation rmse) may grow by this fraction ...
  double rpe_abs = 0.002;        // ... plus this many metres
};

// One scenario x system. `mode` is the system's name (the key is "mode" for the built-in modes,
// "system" for the others; both are read).
struct BaselineEntry {
  std::string scenario, mode;
  std::optional<double> success_rate;  // k/N of the runs; absent in entries of one run
  int runs = 1;
  std::optional<double> duration_s;  // set: figures of runs cut with --duration (short suites)
  double completion = 0.0, ate_pct = 0.0, rpe = 0.0;  // rpe = rpe_trans.rmse
  std::optional<Tolerance> tolerance;                 // overrides the file's default
};

struct Baseline {
  Tolerance default_tolerance;
  std::vector<BaselineEntry> entries;
  const BaselineEntry* Find(const std::string& scenario, const std::string& mode,
                            std::optional<double> duration_s = std::nullopt) const;
};

// Strict reader: a parse error or an unknown/mistyped key throws InputError naming the file and
// the key path (e.g. "baseline.json: runs[2].ate_pct: expected a number").
Baseline LoadBaseline(const std::filesystem::path& path);
std::string BaselineToJson(const Baseline& baseline);

// Replaces or adds the entries of the given (non-stress) records; keeps the others. Records of
// a system with several runs are entered as their aggregate (success rate, median figures).
void UpdateBaseline(const std::vector<Record>& records, Baseline* baseline);

// Sets record["status"] (pass | regression | failed) and, against a baseline entry,
// record["baseline"] and record["regression_reasons"]. A failed run whose baseline completed is
// listed as a regression too (record["regressed"] = true), with status failed.
void AssignStatus(const Baseline* baseline, Record* record);

// True when the record counts as a regression for the exit code.
bool IsRegression(const Record& record);

}  // namespace abslam::suite
