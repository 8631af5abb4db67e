#include "tools/suite/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

extern char** environ;

namespace abslam::suite {
namespace {

using Clock = std::chrono::steady_clock;

// Process groups of running children, so that a suite killed with SIGINT/SIGTERM takes its
// jobs with it (async-signal-safe: fixed slots of atomics).
constexpr int kMaxChildren = 256;
std::atomic<pid_t> g_children[kMaxChildren];

void RegisterChild(pid_t pgid) {
  for (auto& slot : g_children) {
    pid_t expected = 0;
    if (slot.compare_exchange_strong(expected, pgid)) return;
  }
}

void UnregisterChild(pid_t pgid) {
  for (auto& slot : g_children) {
    pid_t expected = pgid;
    if (slot.compare_exchange_strong(expected, 0)) return;
  }
}

extern "C" void KillChildrenAndDie(int sig) {
  for (auto& slot : g_children) {
    const pid_t pgid = slot.load();
    if (pgid > 0) ::kill(-pgid, SIGKILL);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int PidfdOpen(pid_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
#else
  errno = ENOSYS;
  return -1;
#endif
}

// Waits for `pid` until `deadline_s` seconds after `start` (no limit when <= 0). Returns true
// when the child ended by itself (it is not reaped yet).
bool WaitForExit(pid_t pid, Clock::time_point start, double timeout_s) {
  const int pidfd = PidfdOpen(pid);
  if (pidfd >= 0) {
    for (;;) {
      int wait_ms = -1;
      if (timeout_s > 0) {
        const double left = timeout_s - SecondsSince(start);
        if (left <= 0) {
          ::close(pidfd);
          return false;
        }
        wait_ms = static_cast<int>(left * 1000.0) + 1;
      }
      pollfd pfd{pidfd, POLLIN, 0};
      const int rc = ::poll(&pfd, 1, wait_ms);
      if (rc > 0) {
        ::close(pidfd);
        return true;
      }
      if (rc < 0 && errno != EINTR) break;
    }
    ::close(pidfd);
  }
  // Fallback for kernels without pidfd: check every 20 ms.
  for (;;) {
    siginfo_t info{};
    info.si_pid = 0;
    if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        info.si_pid == pid) {
      return true;
    }
    if (timeout_s > 0 && SecondsSince(start) >= timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string QuoteForLog(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !a.empty() && a.find_first_of(" \t'\"\\$") == std::string::npos;
    line += plain ? a : "'" + a + "'";
  }
  return line;
}

}  // namespace

std::string FindOnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(candidate)) {
      return candidate;
    }
  }
  return name;
}

void KillChildrenOnTermination() {
  struct sigaction sa {};
  sa.sa_handler = KillChildrenAndDie;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

std::string ProcessResult::Describe() const {
  std::ostringstream s;
  if (!started) {
    s << "could not start";
  } else if (timed_out) {
    s << "timed out after " << wall_s << " s (process group killed)";
  } else if (exited) {
    s << "exit " << exit_code;
  } else {
    s << "signal " << term_signal << " (" << ::strsignal(term_signal) << ")";
  }
  return s.str();
}

ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::filesystem::path& log_path, double timeout_s) {
  ProcessResult result;
  if (argv.empty()) return result;
  {
    std::ofstream log(log_path, std::ios::app);
    log << "$ " << QuoteForLog(argv) << "\n";
  }
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (log_fd < 0) return result;
  // Everything the child needs is prepared before fork: it only calls async-signal-safe code.
  const std::string program = FindOnPath(argv[0]);  // before fork: execvp is not async-signal-safe
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const auto start = Clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    return result;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::execv(program.c_str(), cargv.data());
    static const char kMsg[] = "exec failed\n";
    ssize_t ignored = ::write(2, kMsg, sizeof(kMsg) - 1);
    (void)ignored;
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also in the parent: no race with kill() below
  RegisterChild(pid);
  ::close(log_fd);
  result.started = true;
  const bool ended = WaitForExit(pid, start, timeout_s);
  // Kill the whole group: on timeout the job itself, otherwise any stragglers it left.
  ::kill(-pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  UnregisterChild(pid);
  result.wall_s = SecondsSince(start);
  result.timed_out = !ended;
  if (WIFEXITED(status)) {
    result.exited = true;
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.term_signal = WTERMSIG(status);
  }
  if (result.timed_out) result.exited = false;
  {
    std::ofstream log(log_path, std::ios::app);
    log << "# " << result.Describe() << ", " << result.wall_s << " s\n";
  }
  return result;
}

SpawnResult SpawnSystem(const std::vector<std::string>& argv, const SpawnOptions& o) {
  SpawnResult result;
  if (argv.empty()) {
    result.spawn_error = "empty argv";
    return result;
  }
  {
    std::ofstream log(o.log_path, std::ios::app);
    log << "$ " << QuoteForLog(argv) << "\n";
  }
  const int log_fd = ::open(o.log_path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    result.spawn_error = "cannot open " + o.log_path.string() + ": " + std::strerror(errno);
    return result;
  }
  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0) {
    ::close(log_fd);
    result.spawn_error = std::string("pipe: ") + std::strerror(errno);
    return result;
  }
  // The environment: the suite's, with the system's own variables on top.
  std::map<std::string, std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : o.env) env[k] = v;
  std::vector<std::string> env_strings;
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> cenv, cargv;
  for (auto& e : env_strings) cenv.push_back(e.data());
  cenv.push_back(nullptr);
  std::vector<std::string> args = argv;
  for (auto& a : args) cargv.push_back(a.data());
  cargv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 1);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);
  if (!o.cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, o.cwd.c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const auto start = Clock::now();
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, args[0].c_str(), &actions, &attr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(pipe_fd[1]);
  if (rc != 0) {
    ::close(pipe_fd[0]);
    ::close(log_fd);
    result.spawn_error = args[0] + ": " + std::strerror(rc);
    return result;
  }
  RegisterChild(pid);
  result.started = true;
  char buf[65536];
  // Copies what the child wrote so far into the log, up to the cap. False at EOF.
  auto drain = [&](int wait_ms) {
    pollfd pfd{pipe_fd[0], POLLIN, 0};
    if (::poll(&pfd, 1, wait_ms) <= 0) return true;
    const ssize_t n = ::read(pipe_fd[0], buf, sizeof(buf));
    if (n <= 0) return n < 0 && errno == EINTR;
    const size_t keep =
        std::min<size_t>(n, o.log_cap_bytes - std::min(o.log_cap_bytes, result.log_bytes));
    if (keep > 0 && ::write(log_fd, buf, keep) == static_cast<ssize_t>(keep)) {
      result.log_bytes += keep;
    }
    result.log_dropped += static_cast<size_t>(n) - keep;
    return true;
  };
  auto exited = [&] {
    siginfo_t info{};
    return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
           info.si_pid == pid;
  };
  bool pipe_open = true, term_sent = false;
  Clock::time_point term_at;
  for (;;) {
    if (exited()) break;
    const double t = SecondsSince(start);
    if (!term_sent && o.timeout_s > 0 && t >= o.timeout_s) {
      ::kill(-pid, SIGTERM);
      term_sent = true;
      term_at = Clock::now();
    }
    if (term_sent && SecondsSince(term_at) >= o.grace_s) break;
    if (pipe_open) {
      pipe_open = drain(20);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // Whatever is left of the group (the process itself on timeout, or children it forked).
  ::kill(-pid, SIGKILL);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  UnregisterChild(pid);
  // The group is dead: the rest of the pipe is there at once.
  const auto drain_start = Clock::now();
  while (pipe_open && SecondsSince(drain_start) < 2.0) pipe_open = drain(50);
  ::close(pipe_fd[0]);
  if (result.log_dropped > 0) {
    const std::string note = "\n# log capped at " + std::to_string(o.log_cap_bytes) + " bytes; " +
                             std::to_string(result.log_dropped) + " bytes dropped\n";
    ssize_t ignored = ::write(log_fd, note.data(), note.size());
    (void)ignored;
  }
  ::close(log_fd);
  result.wall_s = SecondsSince(start);
  result.peak_rss_kb = usage.ru_maxrss;
  result.timed_out = term_sent;
  if (WIFEXITED(status)) {
    result.exited = !result.timed_out;
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.term_signal = WTERMSIG(status);
  }
  {
    std::ofstream log(o.log_path, std::ios::app);
    log << "\n# " << result.Describe() << ", " << result.wall_s << " s\n";
  }
  return result;
}

std::string CaptureOutput(const std::vector<std::string>& argv, double timeout_s) {
  char tmpl[] = "/tmp/abslam-capture-XXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd < 0) return {};
  ::close(fd);
  const std::filesystem::path tmp(tmpl);
  std::filesystem::remove(tmp);
  const ProcessResult r = RunProcess(argv, tmp, timeout_s);
  std::string out;
  if (r.Ok()) {
    std::ifstream in(tmp);
    std::string line;
    std::getline(in, line);  // the "$ command" line
    while (std::getline(in, line)) {
      if (line.rfind("# exit", 0) == 0) continue;
      out += line + "\n";
    }
  }
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

}  // namespace abslam::suite
