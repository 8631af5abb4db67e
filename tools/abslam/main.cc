// abslam: one program, subcommands generate, run, eval, suite, stress, shake
// (docs/architecture.md).
#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <vector>

#include "slam/util/error.h"
#include "tools/abslam/command.h"

int main(int argc, char** argv) {
  CLI::App app{"abslam: ORB-SLAM3AB monocular SLAM, bumpy-road simulator and evaluation harness"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "abslam 0.1.0");
  std::vector<abslam::cli::Command> commands = {
      abslam::cli::AddGenerate(app), abslam::cli::AddRun(app),    abslam::cli::AddEval(app),
      abslam::cli::AddSuite(app),    abslam::cli::AddStress(app), abslam::cli::AddShake(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  spdlog::set_pattern("%^[%l]%$ %v");
  spdlog::cfg::load_env_levels();  // SPDLOG_LEVEL=debug shows the SLAM's per-frame decisions
  try {
    for (auto& c : commands) {
      if (c.app->parsed()) return c.run();
    }
  } catch (const abslam::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 3;
  }
  return 2;
}
