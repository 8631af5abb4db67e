// abslam suite / abslam suite merge: generate -> run -> eval for every scenario x system x repeat,
// baseline comparison and the report (docs/systems.md, docs/formats.md).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <thread>

#include "tools/abslam/command.h"
#include "tools/abslam/output_paths.h"
#include "tools/suite/suite.h"

namespace abslam::cli {
namespace {

std::string SelfExe() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

std::string Joined(int argc_hint) {
  (void)argc_hint;
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : all) {
    if (c == '\0') c = ' ';
  }
  while (!all.empty() && all.back() == ' ') all.pop_back();
  return all;
}

void AddRunnerFlags(CLI::App* app, suite::RunnerOptions* r) {
  app->add_option("-j,--jobs", r->parallel, "jobs at once (default: number of cores)");
  app->add_option("--report", r->report_dir, "report folder (results.json, report.md, index.html)")
      ->capture_default_str();
  app->add_option("--cache", r->cache_dir, "cache folder for generated / shaken sequences")
      ->capture_default_str();
  app->add_option("--timeout", r->job_timeout_s,
                  "time limit per job step in seconds; a job over it is killed")
      ->capture_default_str();
  app->add_flag("--resume", r->resume, "keep the results of jobs that completed in an earlier run");
  app->add_option("--abslam", r->abslam_exe, "program whose generate/run/eval/shake are called")
      ->group("");  // hidden: tests substitute stand-ins
}

}  // namespace

Command AddSuite(CLI::App& parent) {
  auto opts = std::make_shared<suite::SuiteOptions>();
  auto merge = std::make_shared<suite::MergeOptions>();
  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false);
  Command cmd;
  cmd.app = parent.add_subcommand("suite",
                                  "generate -> run -> eval for every scenario x mode, compare with "
                                  "the baseline, write the report");
  CLI::App* app = cmd.app;
  opts->runner.parallel = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app->add_option("scenarios", opts->inputs, "scenario files or folders (default: scenarios/)");
  app->add_option("--systems,--modes", opts->modes, kSystemsHelp)->capture_default_str();
  app->add_flag("--quiet", *quiet, "no progress display and no per-job lines");
  app->add_option("--baseline", opts->baseline,
                  "baseline file (default: scenarios/baseline.json if present)");
  app->add_flag("--no-baseline", opts->no_baseline,
                "compare with no baseline (short or partial runs)");
  app->add_flag("--update-baseline", opts->update_baseline,
                "rewrite the baseline from these results");
  app->add_option("--shard", opts->shard, "run only share K of N of the jobs, e.g. 2/4");
  app->add_option("--duration", opts->duration_s,
                  "cut every scenario to this many seconds (generate --duration)");
  app->add_flag("--keep-going", opts->keep_going,
                "run the valid scenarios when some fail validation (exit 2)");
  AddRunnerFlags(app, &opts->runner);

  CLI::App* m = app->add_subcommand("merge", "combine shard reports into one report");
  m->add_option("shard_reports", *merge_dirs, "shard report folders")->required();
  m->add_option("--report", merge->report_dir, "merged report folder")->capture_default_str();
  m->add_option("--baseline", merge->baseline, "re-compare the merged results with this baseline");

  cmd.run = [opts, merge, merge_dirs, m, quiet] {
    opts->runner.progress = DetectProgressStyle(stderr, *quiet);
    const std::string line = Joined(0);
    if (m->parsed()) {
      for (const auto& d : *merge_dirs) merge->shard_dirs.emplace_back(d);
      merge->command_line = line;
      RequireCreatableFolder(merge->report_dir, "--report");
      return MapFilesystemErrors("suite merge", [&] { return suite::MergeReports(*merge); });
    }
    if (opts->runner.abslam_exe == "/proc/self/exe") opts->runner.abslam_exe = SelfExe();
    opts->command_line = line;
    opts->check_settings = CheckRunSettingsText;
    // Before any job: an output folder that cannot be made is bad input, not a failed run.
    RequireCreatableFolder(opts->runner.report_dir, "--report");
    RequireCreatableFolder(opts->runner.cache_dir, "--cache");
    return MapFilesystemErrors("suite", [&] { return suite::RunSuite(*opts); });
  };
  return cmd;
}

}  // namespace abslam::cli
