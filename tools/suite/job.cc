#include "tools/suite/job.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "generator_fingerprint.h"  // build-time, cmake/Fingerprint.cmake
#include "sim/scenario/scenario.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

#ifndef ABSLAM_VERSION
#define ABSLAM_VERSION "0.0.0"
#endif

namespace abslam::suite {
namespace fs = std::filesystem;

namespace {

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

uint64_t Fnv1a(const std::string& data, uint64_t basis) {
  uint64_t h = basis;
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) parts.push_back(Trim(item));
  return parts;
}

}  // namespace

std::string AbslamVersion() { return std::string("abslam ") + ABSLAM_VERSION; }

std::string GeneratorFingerprint() { return ABSLAM_GENERATOR_FINGERPRINT; }

std::string ContentHash(const std::string& data) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%016llx%016llx",
                static_cast<unsigned long long>(Fnv1a(data, 14695981039346656037ull)),
                static_cast<unsigned long long>(Fnv1a(data + "\x01salt", 0x84222325cbf29ce4ull)));
  return buf;
}

std::string Job::SequenceId() const {
  std::string id = input.name;
  if (amplitude) id += "__a" + FormatNumber(*amplitude);
  if (seed) id += "__s" + std::to_string(*seed);
  return id;
}

std::string Job::Id() const {
  std::string id = SequenceId() + "__" + mode;
  if (system && system->Runs() > 1) id += "__r" + std::to_string(repeat);
  return id;
}

int Job::RunSeed() const { return seed.value_or(0) * 1000 + repeat; }

std::string Job::CacheKey() const {
  std::ostringstream key;
  key << AbslamVersion() << " generator " << GeneratorFingerprint() << "\n"
      << (input.is_sequence ? "shake" : "generate") << "\n";
  if (duration_s) key << "--duration=" << FormatNumber(*duration_s) << "\n";
  if (amplitude)
    key << (input.is_sequence ? "--amp-deg=" : "--shake=") << FormatNumber(*amplitude) << "\n";
  if (seed) key << "--seed=" << *seed << "\n";
  if (input.is_sequence) key << "--exposure-ms=" << FormatNumber(exposure_ms) << "\n";
  key << input.content;
  return SequenceId() + "-" + ContentHash(key.str()).substr(0, 16);
}

std::vector<double> ParseAmplitudes(const std::string& text) {
  std::set<double> values;
  for (const auto& a : SplitComma(text)) {
    char* end = nullptr;
    const double v = std::strtod(a.c_str(), &end);
    if (a.empty() || end == a.c_str() || *end != '\0' || !std::isfinite(v) || v < 0) {
      throw InputError("--amplitudes: '" + a + "' is not a non-negative number");
    }
    values.insert(v);
  }
  if (values.empty()) throw InputError("--amplitudes: empty list");
  return {values.begin(), values.end()};
}

bool Shard::Contains(int job_index, int job_count) const {
  // Contiguous blocks in job order: a scenario's modes stay on one shard where possible,
  // so a shard generates each sequence once.
  const long begin = static_cast<long>(k - 1) * job_count / n;
  const long end = static_cast<long>(k) * job_count / n;
  return job_index >= begin && job_index < end;
}

Shard ParseShard(const std::string& text) {
  static const std::regex kShard(R"(^\s*(\d+)\s*/\s*(\d+)\s*$)");
  std::smatch m;
  Shard shard;
  if (std::regex_match(text, m, kShard)) {
    shard.k = std::stoi(m[1]);
    shard.n = std::stoi(m[2]);
    if (shard.n >= 1 && shard.k >= 1 && shard.k <= shard.n) return shard;
  }
  throw InputError("--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. 1/4");
}

SuiteInput LoadScenario(const fs::path& path) {
  SuiteInput in;
  in.path = path;
  in.content = ReadFileToString(path);
  YAML::Node root;
  try {
    root = YAML::Load(in.content);
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap())
    throw InputError(path.string() + ": expected a YAML mapping (docs/scenarios.md)");
  const YAML::Node name = root["name"];
  if (!name || !name.IsScalar()) throw InputError(path.string() + ": name: required key missing");
  in.name = name.as<std::string>();
  static const std::regex kName("^[a-z0-9-]+$");
  if (!std::regex_match(in.name, kName)) {
    throw InputError(path.string() + ": name: '" + in.name + "' must match [a-z0-9-]+");
  }
  // The generator's own strict schema: unknown keys, wrong types, values out of range.
  sim::ParseScenario(in.content, path.string());
  return in;
}

bool IsSequenceFolder(const fs::path& dir) {
  return fs::is_directory(dir / "image_0") || fs::is_directory(dir / "mav0") ||
         fs::is_regular_file(dir / "rgb.txt");
}

SuiteInput LoadSequenceInput(const fs::path& dir) {
  if (!fs::is_directory(dir) || !IsSequenceFolder(dir)) {
    throw InputError(dir.string() +
                     ": not a sequence folder (expected image_0/, mav0/ or rgb.txt)");
  }
  if (!fs::is_regular_file(dir / "groundtruth.txt")) {
    throw InputError(dir.string() + "/groundtruth.txt: missing (shake needs TUM ground truth)");
  }
  SuiteInput in;
  in.path = fs::absolute(dir).lexically_normal();
  in.is_sequence = true;
  in.name = in.path.filename().string();
  if (in.name.empty()) in.name = in.path.parent_path().filename().string();
  for (char& c : in.name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '-';
  }
  // Fingerprint: where the sequence really is (links resolved, so two spellings of one folder
  // share a cache entry), its index and calibration files and the image list (not the pixels).
  std::ostringstream fp;
  fp << fs::weakly_canonical(in.path).string() << "\n";
  for (const char* f : {"groundtruth.txt", "times.txt", "calib.txt", "rgb.txt", "calib.yaml",
                        "mav0/cam0/data.csv", "mav0/cam0/sensor.yaml"}) {
    if (fs::is_regular_file(dir / f)) fp << f << "\n" << ReadFileToString(dir / f);
  }
  in.content = fp.str();
  return in;
}

std::vector<SuiteInput> CollectScenarios(const std::vector<std::string>& paths,
                                         std::vector<InputProblem>* problems) {
  std::vector<fs::path> files;
  for (const auto& p : paths) {
    const fs::path path(p);
    if (fs::is_directory(path)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(path)) {
        const auto ext = e.path().extension();
        if (e.is_regular_file() && (ext == ".yaml" || ext == ".yml")) found.push_back(e.path());
      }
      std::sort(found.begin(), found.end());
      if (found.empty())
        problems->push_back({path, path.string() + ": no *.yaml scenarios in folder"});
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(path)) {
      files.push_back(path);
    } else {
      problems->push_back({path, path.string() + ": no such scenario file or folder"});
    }
  }
  std::vector<SuiteInput> inputs;
  std::map<std::string, fs::path> seen;
  for (const auto& f : files) {
    try {
      SuiteInput in = LoadScenario(f);
      auto [it, fresh] = seen.emplace(in.name, f);
      if (!fresh) {
        problems->push_back(
            {f, f.string() + ": name: '" + in.name + "' also used by " + it->second.string()});
        continue;
      }
      inputs.push_back(std::move(in));
    } catch (const InputError& e) {
      problems->push_back({f, e.what()});
    }
  }
  return inputs;
}

void AddSystemJobs(const Job& base, const SystemSpec& system, std::vector<Job>* jobs) {
  const auto spec = std::make_shared<const SystemSpec>(system);
  for (int r = 0; r < system.Runs(); ++r) {
    Job j = base;
    j.index = static_cast<int>(jobs->size());
    j.mode = system.name;
    j.system = spec;
    j.repeat = r;
    jobs->push_back(std::move(j));
  }
}

std::vector<Job> MakeSuiteJobs(const std::vector<SuiteInput>& inputs,
                               const std::vector<SystemSpec>& systems,
                               std::optional<double> duration_s) {
  std::vector<Job> jobs;
  for (const auto& in : inputs) {
    Job base;
    base.input = in;
    base.duration_s = duration_s;
    for (const auto& s : systems) AddSystemJobs(base, s, &jobs);
  }
  return jobs;
}

std::vector<std::string> SystemNames(const std::vector<SystemSpec>& systems) {
  std::vector<std::string> names;
  for (const auto& s : systems) names.push_back(s.name);
  return names;
}

}  // namespace abslam::suite
