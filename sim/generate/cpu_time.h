// CPU time of this thread and of named thread groups, for the generator's cost report.
#pragma once

#include <string>

namespace abslam::sim {

// CPU seconds of the calling thread.
double ThreadCpuSeconds();
// CPU seconds of this process's threads whose name starts with `prefix` (llvmpipe's rasteriser
// threads are "llvmpipe-N"), from /proc; 0 where /proc is not available.
double ThreadsCpuSeconds(const std::string& prefix);
// CPU seconds of the whole process (every thread, not its children).
double ProcessCpuSeconds();

}  // namespace abslam::sim
