// Fuzz entry points: one function per file reader that takes bytes from outside (the scenario
// parser, the TUM trajectory reader, the settings/calibration readers, the results JSON of
// `suite merge`). Each returns 0; bad input must end as abslam::InputError (caught here), any
// other exception or a signal is a finding. Shared by the libFuzzer targets and the replay test.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace abslam::fuzz {

using Entry = int (*)(const uint8_t* data, size_t size);

int FuzzScenario(const uint8_t* data, size_t size);         // sim::ParseScenario
int FuzzTumTrajectory(const uint8_t* data, size_t size);    // eval::ParseTumTrajectory
int FuzzSettingsYaml(const uint8_t* data, size_t size);     // LoadSettings (ORB-SLAM3 YAML)
int FuzzEurocSensorYaml(const uint8_t* data, size_t size);  // ReadEurocSensorYaml
int FuzzKittiCalib(const uint8_t* data, size_t size);       // OpenSequence on a KITTI folder
int FuzzResultsJson(const uint8_t* data, size_t size);      // suite::MergeReports

struct Target {
  std::string name;  // fuzz/corpus/<name>/ holds its seeds, fuzz/regressions/<name>/ its crashes
  Entry entry;
};

// Every target, in the order CI runs them.
const std::vector<Target>& Targets();

// Silences logging (the readers warn on every bad frame) once per process.
void QuietLogging();

}  // namespace abslam::fuzz
