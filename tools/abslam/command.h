// Subcommand plumbing for the `abslam` executable. Each subcommand lives in its own
// cmd_<name>.cc and registers itself through one Add<Name> function.
// Exit codes (docs/formats.md): 0 success, 1 failed check or regression, 2 bad input.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

namespace abslam::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // called after parsing when this subcommand was selected
};

// A subcommand whose options fill one Args struct: sets `*args` to the struct the caller binds
// the options to (on the returned Command's app), and runs `run(**args)` once parsed.
template <typename Args>
Command AddArgsCommand(CLI::App& parent, const std::string& name, const std::string& description,
                       int (*run)(const Args&), std::shared_ptr<Args>* args) {
  *args = std::make_shared<Args>();
  Command cmd;
  cmd.app = parent.add_subcommand(name, description);
  cmd.run = [a = *args, run] { return run(*a); };
  return cmd;
}

Command AddGenerate(CLI::App& parent);
Command AddRun(CLI::App& parent);
Command AddEval(CLI::App& parent);
Command AddSuite(CLI::App& parent);
Command AddStress(CLI::App& parent);
Command AddShake(CLI::App& parent);
Command AddRealism(CLI::App& parent);

// The help text of the `--systems` option of suite and stress.
inline constexpr const char* kSystemsHelp =
    "comma-separated systems: orb, ab, NAME (systems/NAME.yaml) or a system file: an external "
    "program, or a variant of orb or ab with its own settings (docs/systems.md)";

// Checks the text of a settings file as `abslam run --settings` reads it (keys, types, ranges);
// throws InputError naming the key. The suite checks its variants' overlays with it.
void CheckRunSettingsText(const std::string& text);

}  // namespace abslam::cli
