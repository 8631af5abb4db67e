#include "sim/generate/cpu_time.h"

#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace abslam::sim {
namespace {

double Seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace

double ThreadCpuSeconds() { return Seconds(CLOCK_THREAD_CPUTIME_ID); }

double ProcessCpuSeconds() { return Seconds(CLOCK_PROCESS_CPUTIME_ID); }

double ThreadsCpuSeconds(const std::string& prefix) {
  std::error_code ec;
  double ticks = 0.0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream in(task.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    const size_t open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    if (line.compare(open + 1, prefix.size(), prefix) != 0) continue;
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    double utime = 0.0, stime = 0.0;
    for (int i = 0; i < 13 && rest >> field; ++i) {  // fields 3..15 of proc(5)
      if (i == 11) utime = std::atof(field.c_str());
      if (i == 12) stime = std::atof(field.c_str());
    }
    ticks += utime + stime;
  }
  return ticks / double(sysconf(_SC_CLK_TCK));
}

}  // namespace abslam::sim
