// Test helpers for driving the `abslam` executable as a user would: fork/exec with a working
// folder, captured stdout/stderr, a time limit (SIGKILL past it), and the exit code or signal.
// Also copies a slice of the real KITTI clip into a temp folder. Shared by the badinput, faults
// and determinism tests.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/common/real_data.h"

namespace abslam::testing_cli {

namespace fs = std::filesystem;

inline fs::path AbslamExe() { return fs::path(ABSLAM_BINARY_DIR) / "abslam"; }
inline fs::path KittiClip() { return testing_data::KittiClip(); }

struct CliResult {
  bool exited = false;  // normal exit (else killed by a signal)
  int code = -1;        // exit code when exited
  int signal = 0;       // terminating signal otherwise
  bool timed_out = false;
  std::string out, err;
  std::string Describe() const {
    std::ostringstream s;
    if (timed_out) s << "timed out (killed); ";
    if (exited) {
      s << "exit " << code;
    } else {
      s << "signal " << signal;
    }
    s << "\n--- stderr (first 2000 chars) ---\n" << err.substr(0, 2000);
    return s.str();
  }
};

inline std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Starts `abslam args...` in `cwd`; returns the child's pid. stdout/stderr go to the files.
inline pid_t SpawnAbslam(const std::vector<std::string>& args, const fs::path& cwd,
                         const fs::path& out_file, const fs::path& err_file) {
  std::vector<std::string> argv_s = {AbslamExe().string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid` up to `timeout_s`; kills its process group past it.
inline CliResult WaitAbslam(pid_t pid, double timeout_s, const fs::path& out_file,
                            const fs::path& err_file) {
  CliResult r;
  int status = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) {
      r.timed_out = true;
      ::kill(-pid, SIGKILL);
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.exited = WIFEXITED(status);
  r.code = r.exited ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  r.out = ReadAll(out_file);
  r.err = ReadAll(err_file);
  return r;
}

// Runs `abslam args...` in `cwd` with a time limit. Output captured next to nothing in `cwd`
// (files under `io_dir`, default the system temp folder) so that `cwd` listings stay clean.
inline CliResult RunAbslam(const std::vector<std::string>& args, const fs::path& cwd,
                           double timeout_s = 120.0, fs::path io_dir = {}) {
  if (io_dir.empty()) io_dir = fs::temp_directory_path();
  static int counter = 0;
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const fs::path out_file = io_dir / ("abslam-cli-" + tag + ".out");
  const fs::path err_file = io_dir / ("abslam-cli-" + tag + ".err");
  const pid_t pid = SpawnAbslam(args, cwd, out_file, err_file);
  CliResult r = WaitAbslam(pid, timeout_s, out_file, err_file);
  std::error_code ec;
  fs::remove(out_file, ec);
  fs::remove(err_file, ec);
  return r;
}

// Every path below `dir`, relative, recursively (for "nothing new was written" checks).
inline std::set<std::string> Listing(const fs::path& dir) {
  std::set<std::string> all;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return all;
  for (auto it =
           fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    all.insert(fs::relative(it->path(), dir, ec).string());
  }
  return all;
}

// One folder per test process, /tmp/abslam-cli-<pid>/, removed when the process exits (also
// after a failed assertion; set ABSLAM_KEEP_TEST_DIRS=1 to keep it for a look). A crashed
// process leaves it, and the next process with the same pid starts it afresh.
inline const fs::path& CliProcessDir() {
  struct Owner {
    fs::path dir;
    Owner() : dir(fs::temp_directory_path() / ("abslam-cli-" + std::to_string(::getpid()))) {
      fs::remove_all(dir);
      fs::create_directories(dir);
    }
    ~Owner() {
      std::error_code ec;
      if (!std::getenv("ABSLAM_KEEP_TEST_DIRS")) fs::remove_all(dir, ec);
    }
  };
  static const Owner owner;
  return owner.dir;
}

// A fresh, empty folder inside CliProcessDir().
inline fs::path FreshDir(const std::string& name) {
  const fs::path dir = CliProcessDir() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Copies frames [first, first + count) of the KITTI clip into `dst` in KITTI layout
// (image_0/NNNNNN.png renumbered from 0, times.txt, calib.txt, groundtruth.txt, poses.txt cut to
// the same frames; times keep their original values).
inline void CopyKittiSlice(const fs::path& dst, int first, int count) {
  const fs::path src = KittiClip();
  fs::create_directories(dst / "image_0");
  fs::copy_file(src / "calib.txt", dst / "calib.txt", fs::copy_options::overwrite_existing);
  auto lines = [](const fs::path& p) {
    std::vector<std::string> v;
    std::ifstream in(p);
    for (std::string l; std::getline(in, l);) {
      if (!l.empty() && l[0] != '#') v.push_back(l);
    }
    return v;
  };
  const std::vector<std::string> times = lines(src / "times.txt");
  const std::vector<std::string> gt = lines(src / "groundtruth.txt");
  const std::vector<std::string> poses = lines(src / "poses.txt");
  std::ofstream t(dst / "times.txt"), g(dst / "groundtruth.txt"), p(dst / "poses.txt");
  for (int i = 0; i < count; ++i) {
    const int k = first + i;
    std::ostringstream from, to;
    from << std::setw(6) << std::setfill('0') << k << ".png";
    to << std::setw(6) << std::setfill('0') << i << ".png";
    fs::copy_file(src / "image_0" / from.str(), dst / "image_0" / to.str(),
                  fs::copy_options::overwrite_existing);
    if (k < static_cast<int>(times.size())) t << times[size_t(k)] << "\n";
    if (k < static_cast<int>(gt.size())) g << gt[size_t(k)] << "\n";
    if (k < static_cast<int>(poses.size())) p << poses[size_t(k)] << "\n";
  }
}

}  // namespace abslam::testing_cli
