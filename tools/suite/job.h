// The suite's job model: inputs (scenario files or recorded sequence folders), the jobs
// (input x system x repeat [x amplitude x seed]), the content-hash cache key of each job's
// sequence, and the deterministic shard share. No I/O beyond reading the inputs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tools/suite/system.h"

namespace abslam::suite {

// One scenario YAML, or a recorded sequence folder with ground truth (stress / shake).
struct SuiteInput {
  std::filesystem::path path;
  std::string name;          // scenario `name`, or the folder name for a sequence
  bool is_sequence = false;  // true: a recorded folder, shaken with `abslam shake`
  std::string content;       // scenario text; for a sequence, a fingerprint of its index files
};

struct Job {
  int index = 0;  // position in the full, unsharded job list
  SuiteInput input;
  std::string mode;  // the system's name ("orb", "ab", or a system file's name)
  std::shared_ptr<const SystemSpec> system;  // set by MakeSuiteJobs / MakeStressJobs
  int repeat = 0;                            // 0 .. system->Runs() - 1
  std::optional<double> amplitude;           // stress: shake.scale, or degrees for a sequence
  std::optional<int> seed;                   // stress on a sequence: vibration seed
  std::optional<double> duration_s;          // generate --duration
  double exposure_ms = 10.0;                 // shake --exposure-ms (sequences only)

  // Folder-safe unique id, e.g. "bumpy-day__ab", "kitti-07__a2__s1__orb", or with repeats
  // "bumpy-day__orbslam3-mono__r2".
  std::string Id() const;
  // The value of {seed}: 1000 x the stress seed (0 without one) + the repeat.
  int RunSeed() const;
  // Id of the sequence this job runs on (shared by the modes of one input/amplitude/seed).
  std::string SequenceId() const;
  // Hash of the input content, the generate/shake overrides, the abslam version string and the
  // generator fingerprint.
  std::string CacheKey() const;
};

// Version string folded into every cache key ("abslam 0.1.0").
std::string AbslamVersion();
// Hash of the generator's sources at build time (cmake/Fingerprint.cmake), also in every
// sequence cache key: a changed renderer, scene or shake never reuses a stale cached sequence.
std::string GeneratorFingerprint();

// 128-bit content hash as 32 hex digits (two independent FNV-1a 64 lanes). Not cryptographic:
// it only keys a local cache.
std::string ContentHash(const std::string& data);

// Parses "0,0.5,1,2,4" (non-negative, strictly increasing after sorting duplicates away).
std::vector<double> ParseAmplitudes(const std::string& text);

struct Shard {
  int k = 1, n = 1;  // 1 <= k <= n
  bool Contains(int job_index, int job_count) const;
};
// Parses "K/N". Throws InputError ("--shard 3/2: expected K/N with 1 <= K <= N").
Shard ParseShard(const std::string& text);

// Reads a scenario file and validates it with the generator's strict schema (sim/scenario).
// Throws InputError naming the file and the key path when it does not validate.
SuiteInput LoadScenario(const std::filesystem::path& path);

// A recorded sequence folder for stress/shake: must hold groundtruth.txt. Throws InputError.
SuiteInput LoadSequenceInput(const std::filesystem::path& dir);

// True when `dir` looks like a recorded sequence (image_0/, mav0/, or rgb.txt) and not a
// folder of scenario files.
bool IsSequenceFolder(const std::filesystem::path& dir);

struct InputProblem {
  std::filesystem::path path;
  std::string message;
};

// Expands files and folders (a folder contributes its *.yaml / *.yml, sorted by name) into
// scenarios. Bad scenarios go to `problems` (message names the file); duplicate names too.
std::vector<SuiteInput> CollectScenarios(const std::vector<std::string>& paths,
                                         std::vector<InputProblem>* problems);

// Input-major, then system, then repeat: every repeat of a system is a job of its own.
std::vector<Job> MakeSuiteJobs(const std::vector<SuiteInput>& inputs,
                               const std::vector<SystemSpec>& systems,
                               std::optional<double> duration_s);

// Appends one job per run of `system` (repeats), copies of `base` numbered on from the list.
void AddSystemJobs(const Job& base, const SystemSpec& system, std::vector<Job>* jobs);

// The system's name of each spec, in order.
std::vector<std::string> SystemNames(const std::vector<SystemSpec>& systems);

}  // namespace abslam::suite
