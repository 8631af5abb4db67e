// ORB-SLAM3 settings YAML (File.version "1.0" with Camera1.*, or the legacy Camera.* keys),
// read with cv::FileStorage. Known keys are type-checked strictly; keys of other ORB-SLAM3
// sections (Viewer.*, IMU.*, ...) are accepted and ignored; this project's own keys
// (Flow.*, Tracking.*) are collected as typed values for the layer that owns them.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "slam/feature/orb_extractor.h"
#include "slam/geometry/camera.h"

namespace abslam {

struct Sequence;

struct SettingsValue {
  enum class Type { kInt, kReal, kString } type = Type::kInt;
  int int_value = 0;
  double real_value = 0.0;
  std::string string_value;
};

struct Settings {
  std::optional<PinholeCamera> camera;  // when the file has Camera1.* / Camera.* intrinsics
  std::optional<double> fps;
  std::optional<bool> rgb;
  // Extractor fields present in the file; the rest keep their defaults.
  std::optional<int> n_features, n_levels, ini_th_fast, min_th_fast;
  std::optional<double> scale_factor;
  // "Flow.budget" -> value, etc. The owner validates names and ranges.
  std::map<std::string, SettingsValue> project_keys;

  // Fills the present extractor fields into `options`.
  void ApplyTo(OrbExtractorOptions* options) const;
  // Overrides the sequence's camera (keeping its image size when the file has none), fps and
  // colour order with the values present in the file (`--settings`).
  void ApplyTo(Sequence* sequence) const;
};

// Throws InputError naming the file and key (e.g. "ORBextractor.nFeatures: expected an integer").
Settings LoadSettings(const std::filesystem::path& path);

}  // namespace abslam
