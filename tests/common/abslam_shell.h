// Test helpers for tests that run the built `abslam` through the shell with one argument string
// and read the files it writes whole. (tests/tools/badinput/cli_run.h drives it with fork/exec,
// a working folder and a time limit instead.)
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace abslam::testing_shell {

// The abslam of this build.
inline std::string AbslamPath() { return std::string(ABSLAM_BINARY_DIR) + "/abslam"; }

struct ShellResult {
  int code = -1;       // exit code; -1 when the command did not exit normally
  std::string output;  // stdout and stderr, interleaved
};

// Runs `abslam ARGS` (ARGS as the shell splits it) and collects its output.
inline ShellResult RunAbslam(const std::string& args) {
  const std::string cmd = AbslamPath() + " " + args + " 2>&1";
  ShellResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The whole file, bytes as they are; empty when it cannot be read.
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace abslam::testing_shell
