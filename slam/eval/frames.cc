#include "slam/eval/frames.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "slam/io/sequence.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam::eval {

std::vector<double> SequenceFrameTimestamps(const std::filesystem::path& sequence_dir) {
  const Sequence seq = OpenSequence(sequence_dir);
  Require(!seq.frames.empty(),
          "--sequence " + sequence_dir.string() + ": the folder lists no frames");
  std::vector<double> stamps;
  stamps.reserve(seq.frames.size());
  for (const SequenceFrame& f : seq.frames)
    stamps.push_back(1e-9 * static_cast<double>(f.timestamp_ns));
  return stamps;
}

std::vector<double> ParseFrameTimestamps(const std::string& text, const std::string& name) {
  std::vector<double> stamps;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const size_t end = line.find_first_of(" \t\r,", first);
    const std::string field = line.substr(first, end == std::string::npos ? end : end - first);
    char* stop = nullptr;
    errno = 0;
    const double t = std::strtod(field.c_str(), &stop);
    Require(stop != field.c_str() && *stop == '\0' && errno == 0 && std::isfinite(t),
            name + ":" + std::to_string(number) + ": expected a timestamp in seconds, got '" +
                field + "'");
    Require(stamps.empty() || t > stamps.back(), name + ":" + std::to_string(number) +
                                                     ": timestamp " + field +
                                                     " is not after the previous frame's");
    stamps.push_back(t);
  }
  Require(!stamps.empty(), name + ": no frame listed (expected one timestamp in seconds per line)");
  return stamps;
}

std::vector<double> ReadFrameTimestamps(const std::filesystem::path& path) {
  return ParseFrameTimestamps(ReadFileToString(path), path.string());
}

}  // namespace abslam::eval
