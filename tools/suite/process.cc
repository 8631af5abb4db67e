#include "tools/suite/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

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

// Finds a program without a slash on PATH (before fork: execvp is not async-signal-safe).
std::string ResolveProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return name;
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
  const std::string program = ResolveProgram(argv[0]);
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
