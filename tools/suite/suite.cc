#include "tools/suite/suite.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <set>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tools/suite/record.h"
#include "tools/suite/report.h"
#include "tools/suite/stress.h"

namespace abslam::suite {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool AnyCrash(const std::vector<Record>& records) {
  for (const auto& r : records) {
    if (r.contains("error")) return true;
  }
  return false;
}

int ExitCode(const std::vector<Record>& records, const std::vector<Aggregate>& aggregates) {
  int regressions = 0;
  for (const auto& r : records) regressions += IsRegression(r);
  for (const auto& a : aggregates) regressions += a.Regressed();
  if (regressions) spdlog::warn("{} regression(s) against the baseline", regressions);
  if (AnyCrash(records)) spdlog::warn("some jobs crashed or timed out: see their logs");
  return regressions || AnyCrash(records) ? 1 : 0;
}

std::map<std::string, std::string> Labels(const std::vector<SystemSpec>& systems) {
  std::map<std::string, std::string> labels;
  for (const auto& s : systems) labels[s.name] = s.Label();
  return labels;
}

// Aggregates of the records, compared with the baseline (the built-in modes' figures are
// compared run by run in AssignStatus; their success rate here).
std::vector<Aggregate> Aggregates(const std::vector<Record>& records, const Baseline* baseline,
                                  const SuccessCriterion& criterion = {}) {
  std::vector<Aggregate> out = AggregateRecords(records, criterion);
  if (baseline) {
    for (auto& a : out) CompareAggregate(*baseline, !BuiltinSystem(a.system).has_value(), &a);
  }
  return out;
}

ReportInfo BaseInfo(const std::string& kind, const std::string& title,
                    const std::string& command_line) {
  ReportInfo info;
  info.kind = kind;
  info.title = title;
  SetCommits(&info, BuildCommit(), SourceTreeCommit());
  info.machine = MachineInfo();
  info.command_line = command_line;
  return info;
}

}  // namespace

fs::path DefaultSystemsDir() {
  if (fs::is_directory("systems")) return "systems";
#ifdef ABSLAM_SOURCE_TREE
  return fs::path(ABSLAM_SOURCE_TREE) / "systems";
#else
  return "systems";
#endif
}

int RunSuite(const SuiteOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SystemSpec> systems =
      ResolveSystems(o.modes, o.systems_dir.empty() ? DefaultSystemsDir() : o.systems_dir,
                     "--systems/--modes", o.check_settings);
  const std::vector<std::string> modes = SystemNames(systems);
  std::optional<Shard> shard;
  if (!o.shard.empty()) shard = ParseShard(o.shard);
  if (o.duration_s) Require(*o.duration_s > 0, "--duration: expected a positive number of seconds");
  o.runner.Check();
  // Baseline: an explicit file must exist (unless it is being created) and parse.
  Require(!(o.no_baseline && o.update_baseline),
          "--no-baseline and --update-baseline exclude each other");
  std::string baseline_path = o.no_baseline ? "" : o.baseline;
  if (!o.no_baseline && baseline_path.empty() && fs::is_regular_file("scenarios/baseline.json")) {
    baseline_path = "scenarios/baseline.json";
  }
  std::optional<Baseline> baseline;
  if (!baseline_path.empty()) {
    if (fs::exists(baseline_path)) {
      baseline = LoadBaseline(baseline_path);
    } else if (!o.update_baseline) {
      throw InputError("--baseline " + baseline_path + ": no such file");
    }
  }
  std::vector<InputProblem> problems;
  const std::vector<std::string> inputs =
      o.inputs.empty() ? std::vector<std::string>{"scenarios"} : o.inputs;
  const std::vector<SuiteInput> scenarios = CollectScenarios(inputs, &problems);
  std::vector<std::string> problem_text;
  for (const auto& p : problems) {
    spdlog::error("{}", p.message);
    problem_text.push_back(p.message);
  }
  if (!problems.empty() && !o.keep_going) {
    throw InputError(
        problems.front().message +
        (problems.size() > 1 ? " (and " + std::to_string(problems.size() - 1) + " more)" : "") +
        "; nothing was run (--keep-going runs the valid scenarios)");
  }
  std::vector<Job> all = MakeSuiteJobs(scenarios, systems, o.duration_s);
  std::vector<Job> jobs;
  for (const auto& j : all) {
    if (!shard || shard->Contains(j.index, static_cast<int>(all.size()))) jobs.push_back(j);
  }
  spdlog::info("suite: {} scenario(s) x {} system(s) (with repeats) = {} job(s){}, -j {}",
               scenarios.size(), modes.size(), all.size(),
               shard ? ", shard " + o.shard + ": " + std::to_string(jobs.size()) : "",
               o.runner.parallel);
  std::vector<Record> records = RunJobs(jobs, o.runner);
  for (auto& r : records) AssignStatus(baseline ? &*baseline : nullptr, &r);
  if (o.update_baseline) {
    Baseline updated = baseline.value_or(Baseline{});
    UpdateBaseline(records, &updated);
    const std::string path = baseline_path.empty() ? "scenarios/baseline.json" : baseline_path;
    WriteFileAtomic(path, BaselineToJson(updated));
    spdlog::info("baseline rewritten: {} ({} entries)", path, updated.entries.size());
  }
  ReportInfo info = BaseInfo("suite", "abslam suite", o.command_line);
  info.modes = modes;
  info.labels = Labels(systems);
  info.aggregates = Aggregates(records, baseline && !o.update_baseline ? &*baseline : nullptr);
  info.problems = problem_text;
  info.baseline_path = baseline ? baseline_path : "";
  info.wall_s = Since(t0);
  WriteReport(o.runner.report_dir, records, info);
  spdlog::info("report: {}/index.html ({:.1f} s)", o.runner.report_dir.string(), info.wall_s);
  if (!problems.empty()) return 2;
  return o.update_baseline ? (AnyCrash(records) ? 1 : 0) : ExitCode(records, info.aggregates);
}

int MergeReports(const MergeOptions& o) {
  Require(!o.shard_dirs.empty(), "suite merge: expected at least one shard report folder");
  std::vector<Record> records;
  std::set<std::string> seen;
  std::vector<std::string> modes;
  std::map<std::string, std::string> labels;
  std::vector<std::string> problems;
  double wall_max = 0.0;
  std::string kind = "suite";
  for (const auto& dir : o.shard_dirs) {
    const fs::path file = dir / "results.json";
    json root;
    try {
      root = json::parse(ReadFileToString(file));
    } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e4002
      throw InputError(file.string() + ": not valid JSON: " + e.what());
    }
    // A shard's results.json is outside input: the typed reading names the file and key path
    // of any mistyped field the merge and the report read.
    const ResultsFile shard = ResultsFile::FromJson(root, file.string());
    kind = shard.kind;
    wall_max = std::max(wall_max, shard.wall_s.value_or(0.0));
    for (const auto& m : shard.modes) {
      if (std::find(modes.begin(), modes.end(), m) == modes.end()) modes.push_back(m);
    }
    problems.insert(problems.end(), shard.bad_inputs.begin(), shard.bad_inputs.end());
    for (const auto& [name, label] : shard.systems) labels[name] = label;
    for (const SuiteRecord& record : shard.results) {
      const std::string id = record.job_id.value_or("");
      if (!seen.insert(id).second) {
        spdlog::warn("merge: {} appears in more than one shard; keeping the first", id);
        continue;
      }
      records.push_back(record.ToJson());
      // Bring the job's files (plot, log) along.
      const fs::path from = dir / "jobs" / id;
      const fs::path to = o.report_dir / "jobs" / id;
      if (!id.empty() && fs::is_directory(from) &&
          fs::weakly_canonical(from) != fs::weakly_canonical(to)) {
        fs::create_directories(to.parent_path());
        std::error_code ec;
        fs::remove_all(to, ec);
        fs::copy(from, to, fs::copy_options::recursive);
      }
    }
  }
  // Records in job order (shards hold contiguous blocks, but the caller may list them in any
  // order).
  std::stable_sort(records.begin(), records.end(), [](const Record& a, const Record& b) {
    return a.value("job_index", 0) < b.value("job_index", 0);
  });
  std::optional<Baseline> baseline;
  if (!o.baseline.empty()) {
    baseline = LoadBaseline(o.baseline);
    for (auto& r : records) AssignStatus(&*baseline, &r);
  }
  ReportInfo info = BaseInfo(
      kind, "abslam suite (merged from " + std::to_string(o.shard_dirs.size()) + " shards)",
      o.command_line);
  if (!modes.empty()) info.modes = modes;
  info.labels = labels;
  info.aggregates = Aggregates(records, baseline ? &*baseline : nullptr);
  info.problems = problems;
  info.baseline_path = o.baseline;
  info.wall_s = wall_max;
  WriteReport(o.report_dir, records, info);
  spdlog::info("merged {} result(s) from {} shard(s) into {}", records.size(), o.shard_dirs.size(),
               o.report_dir.string());
  return ExitCode(records, info.aggregates);
}

int RunStress(const StressOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SystemSpec> systems =
      ResolveSystems(o.modes, o.systems_dir.empty() ? DefaultSystemsDir() : o.systems_dir,
                     "--systems/--modes", o.check_settings);
  const std::vector<std::string> modes = SystemNames(systems);
  const std::vector<double> amplitudes = ParseAmplitudes(o.amplitudes);
  Require(o.seeds >= 1, "--seeds: expected at least 1");
  Require(o.exposure_ms >= 0, "--exposure-ms: expected >= 0");
  o.success.Check();
  o.runner.Check();
  const fs::path in(o.input);
  SuiteInput input;
  if (fs::is_directory(in)) {
    input = LoadSequenceInput(in);
  } else {
    input = LoadScenario(in);
  }
  const std::string unit = input.is_sequence ? "degrees (shake --amp-deg)" : "shake.scale";
  const std::vector<Job> jobs =
      MakeStressJobs(input, amplitudes, systems, o.seeds, o.duration_s, o.exposure_ms);
  spdlog::info("stress: {} x {} amplitude(s) x {} seed(s) x {} system(s) = {} job(s)", input.name,
               amplitudes.size(), o.seeds, modes.size(), jobs.size());
  std::vector<Record> records = RunJobs(jobs, o.runner);
  for (auto& r : records) AssignStatus(nullptr, &r);
  ReportInfo info = BaseInfo("stress", "abslam stress: " + input.name, o.command_line);
  info.modes = modes;
  info.labels = Labels(systems);
  info.aggregates = Aggregates(records, nullptr, o.success);
  info.stress = SummarizeStress(records, amplitudes, modes, unit, o.success);
  info.stress_plot_svg = StressSvg(info.stress, modes);
  info.wall_s = Since(t0);
  WriteReport(o.runner.report_dir, records, info);
  for (const auto& m : modes) {
    const json& b = info.stress["breakdown"][m];
    spdlog::info("breakdown amplitude {}: {}", m,
                 b.is_null() ? "none up to the largest tried" : b.dump());
  }
  spdlog::info("report: {}/index.html ({:.1f} s)", o.runner.report_dir.string(), info.wall_s);
  return AnyCrash(records) ? 1 : 0;
}

}  // namespace abslam::suite
