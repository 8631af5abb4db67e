// abslam stress: sweep the shake amplitude of one scenario (or, for a recorded sequence
// folder, the degrees of `abslam shake`) per system; breakdown amplitude per system and curves.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <thread>

#include "tools/abslam/command.h"
#include "tools/suite/suite.h"

namespace abslam::cli {

Command AddStress(CLI::App& parent) {
  auto o = std::make_shared<suite::StressOptions>();
  auto quiet = std::make_shared<bool>(false);
  Command cmd;
  cmd.app = parent.add_subcommand(
      "stress",
      "sweep shake amplitudes per mode: completion, ATE, RPE and the breakdown amplitude");
  CLI::App* app = cmd.app;
  o->runner.parallel = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o->runner.report_dir = "out/stress";
  app->add_option("input", o->input,
                  "SCENARIO.yaml, or a recorded sequence folder with groundtruth.txt")
      ->required();
  app->add_option("--amplitudes", o->amplitudes,
                  "shake.scale values (degrees for a sequence folder)")
      ->capture_default_str();
  app->add_option("--systems,--modes", o->modes, kSystemsHelp)->capture_default_str();
  app->add_flag("--quiet", *quiet, "no progress display and no per-job lines");
  app->add_option("--seeds", o->seeds,
                  "seeds per amplitude: vibration seeds of a sequence folder's shaken copies, or "
                  "generate --seed 0..N-1 for a scenario (1 = the scenario's own seed)")
      ->capture_default_str();
  app->add_option("--exposure-ms", o->exposure_ms,
                  "sequence folder: exposure blur of the shaken copy")
      ->capture_default_str();
  app->add_option("--duration", o->duration_s, "scenario: cut to this many seconds");
  app->add_option("--success-completion", o->success.min_completion,
                  "a run is ok at this completion or more (and --success-ate); the breakdown "
                  "amplitude is where the runs stop being ok")
      ->capture_default_str();
  app->add_option("--success-ate", o->success.max_ate_pct,
                  "a run is ok at this ATE or less, in % of the path")
      ->capture_default_str();
  app->add_option("-j,--jobs", o->runner.parallel, "jobs at once (default: number of cores)");
  app->add_option("--report", o->runner.report_dir, "report folder")->capture_default_str();
  app->add_option("--cache", o->runner.cache_dir, "cache folder for sequences")
      ->capture_default_str();
  app->add_option("--timeout", o->runner.job_timeout_s, "time limit per job step in seconds")
      ->capture_default_str();
  app->add_flag("--resume", o->runner.resume, "keep the results of jobs that completed before");
  app->add_option("--abslam", o->runner.abslam_exe, "program whose subcommands are called")
      ->group("");
  cmd.run = [o, quiet] {
    o->runner.progress = DetectProgressStyle(stderr, *quiet);
    if (o->runner.abslam_exe == "/proc/self/exe") {
      std::error_code ec;
      const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
      if (!ec) o->runner.abslam_exe = p.string();
    }
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char& c : line) {
      if (c == '\0') c = ' ';
    }
    o->command_line = line;
    o->check_settings = CheckRunSettingsText;
    return suite::RunStress(*o);
  };
  return cmd;
}

}  // namespace abslam::cli
