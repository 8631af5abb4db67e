// The calling thread's CPU time, for per-frame figures that hold on a loaded machine (wall time
// there includes the waits for a core).
#pragma once

#include <ctime>

namespace abslam {

inline double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

}  // namespace abslam
