// The report's facts about where it was made: the machine, the commit, and base64 for the
// images the HTML page embeds.
#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <thread>

#include "build_commit.h"
#include "tools/suite/job.h"
#include "tools/suite/process.h"
#include "tools/suite/report.h"

namespace abslam::suite {
namespace fs = std::filesystem;
using nlohmann::json;

std::string Base64File(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const uint32_t v =
        (uint8_t(data[i]) << 16) | (uint8_t(data[i + 1]) << 8) | uint8_t(data[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < data.size()) {
    uint32_t v = uint8_t(data[i]) << 16;
    if (i + 1 < data.size()) v |= uint8_t(data[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

json MachineInfo() {
  json m;
  char host[256] = {0};
  ::gethostname(host, sizeof(host) - 1);
  m["host"] = host;
  std::string cpu = "unknown";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  m["cpu"] = cpu;
  m["cores"] = std::thread::hardware_concurrency();
  utsname u{};
  if (::uname(&u) == 0) m["os"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
  std::string os_name;
  std::ifstream osr("/etc/os-release");
  for (std::string line; std::getline(osr, line);) {
    if (line.rfind("PRETTY_NAME=", 0) == 0) os_name = line.substr(12);
  }
  if (!os_name.empty()) {
    if (os_name.front() == '"') os_name = os_name.substr(1, os_name.size() - 2);
    m["os"] = os_name + ", " + m.value("os", "");
  }
  m["compiler"] = "g++ " __VERSION__;
  m["abslam"] = AbslamVersion();
  m["generator"] = GeneratorFingerprint();
  return m;
}

std::string SourceTreeCommit() {
#ifdef ABSLAM_SOURCE_TREE
  const std::string dir = ABSLAM_SOURCE_TREE;
  const std::string head = CaptureOutput({"git", "-C", dir, "rev-parse", "HEAD"});
  if (head.empty()) return "unknown";
  const std::string dirty =
      CaptureOutput({"git", "-C", dir, "status", "--porcelain", "--untracked-files=no"});
  return dirty.empty() ? head : head + "-dirty";
#else
  return "unknown";
#endif
}

std::string BuildCommit() { return ABSLAM_BUILD_COMMIT; }

void SetCommits(ReportInfo* info, const std::string& build_commit, const std::string& tree_commit) {
  info->commit = build_commit;
  info->tree_commit =
      tree_commit == "unknown" || tree_commit == build_commit ? std::string() : tree_commit;
}

}  // namespace abslam::suite
