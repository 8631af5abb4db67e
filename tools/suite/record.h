// The typed form of a suite record (one run) and of a report's results.json, as the suite reads
// them back: a shard's report for `suite merge`, a job's result.json for --resume. Every field
// the suite reads has a type here; reading checks it and names the file and key path on a
// mismatch. Keys the suite does not read (eval's other figures) are kept as they are, so a
// record read and written again is unchanged. Schema: docs/systems.md and docs/formats.md.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace abslam::suite {

struct ErrorStatsField {
  std::optional<double> rmse, mean, median, std, min, max;
};

struct SuiteRecord {
  // Identity.
  std::optional<std::string> job_id, scenario, mode, system;
  std::optional<int64_t> job_index, repeat, seed, frames;
  std::optional<double> amplitude, duration_s;
  // Result.
  std::optional<std::string> status, outcome, error, note, log, plot;
  std::optional<double> completion, ate_pct, scale, track_ms_median, track_ms_p95, fps, wall_s;
  std::optional<ErrorStatsField> ate, rpe_trans, rpe_rot_deg;
  // Baseline comparison.
  std::optional<bool> regressed;
  std::optional<std::vector<std::string>> regression_reasons;
  // Every other key, untouched.
  nlohmann::json rest = nlohmann::json::object();

  // Throws InputError "WHERE.key: expected ..." on a mistyped field.
  static SuiteRecord FromJson(const nlohmann::json& j, const std::string& where);
  nlohmann::json ToJson() const;
};

// The parts of results.json that `suite merge` reads.
struct ResultsFile {
  std::string kind = "suite";
  std::optional<double> wall_s;
  std::vector<std::string> modes, bad_inputs;
  std::vector<std::pair<std::string, std::string>> systems;  // name, label
  std::vector<SuiteRecord> results;

  // Throws InputError naming `file` and the key path.
  static ResultsFile FromJson(const nlohmann::json& j, const std::string& file);
};

}  // namespace abslam::suite
