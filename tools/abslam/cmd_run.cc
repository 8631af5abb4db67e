// abslam run: placeholder until its issue lands; it refuses to run rather than pretend.
#include <cstdio>

#include "tools/abslam/command.h"

namespace abslam::cli {

Command AddRun(CLI::App& parent) {
  Command cmd;
  cmd.app = parent.add_subcommand("run", "(not built yet)");
  cmd.app->allow_extras();
  cmd.run = [] {
    std::fprintf(stderr, "abslam run: not available in this build yet\n");
    return 2;
  };
  return cmd;
}

}  // namespace abslam::cli
