// Subcommand plumbing for the `abslam` executable. Each subcommand lives in its own
// cmd_<name>.cc and registers itself through one Add<Name> function.
// Exit codes (docs/formats.md): 0 success, 1 failed check or regression, 2 bad input.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace abslam::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // called after parsing when this subcommand was selected
};

Command AddGenerate(CLI::App& parent);
Command AddRun(CLI::App& parent);
Command AddEval(CLI::App& parent);
Command AddSuite(CLI::App& parent);
Command AddStress(CLI::App& parent);
Command AddShake(CLI::App& parent);

}  // namespace abslam::cli
