// ORB-SLAM3 settings YAML (File.version "1.0" with Camera1.*, or the legacy Camera.* keys),
// read with cv::FileStorage. The camera and ORBextractor.* keys are read and type-checked here;
// every other top-level key is collected as a typed value (Settings::project_keys) for the
// layer that owns it, which sets it through a SettingsRegistry (below): the project's keys are
// registered there, one registry per options struct (slam/system/settings_keys.cc), and a
// namespace with registered keys is strict (an unknown key in it is an error).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "slam/feature/orb_extractor.h"
#include "slam/geometry/camera.h"

namespace abslam {

struct Sequence;

struct SettingsValue {
  // kOther: a sequence, map or matrix (no project key takes one).
  enum class Type { kInt, kReal, kString, kOther } type = Type::kInt;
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
  // Every top-level key but File.version, Camera*.* and ORBextractor.*: "Flow.budget" -> value,
  // "Viewer.KeyFrameSize" -> value, etc. The registry's owner validates names and ranges.
  std::map<std::string, SettingsValue> project_keys;

  // Fills the present extractor fields into `options`.
  void ApplyTo(OrbExtractorOptions* options) const;
  // Overrides the sequence's camera (keeping its image size when the file has none), fps and
  // colour order with the values present in the file (`--settings`).
  void ApplyTo(Sequence* sequence) const;
};

// Throws InputError naming the file and key (e.g. "ORBextractor.nFeatures: expected an integer").
Settings LoadSettings(const std::filesystem::path& path);

// No bound on that side of a range.
constexpr double kNoMax = 1e308;
constexpr double kNoMin = -1e308;

// One settings key as the docs and --print-settings show it.
struct SettingInfo {
  enum class Type { kBool, kInt, kReal } type = Type::kInt;
  std::string key;   // "Mapping.baIterations"
  double min = 0.0;  // the range (bools: [0, 1])
  double max = 0.0;
  bool min_open = false;      // (min, ... instead of [min, ...
  bool max_open = false;      // ..., max) instead of ..., max]
  std::string doc;            // one line
  std::string default_note;   // when the default depends on the sequence, e.g. "nFeatures / 2"
  std::string Range() const;  // "[1, 100]", "(0, 60]", ">= 1", "0 or 1"
  std::string Format(double value) const;
};

// The value of a settings file entry for `info`: the type and the range checked (InputError
// naming the key and what was expected).
double CheckedSettingValue(const SettingInfo& info, const SettingsValue& value);

// The keys of one options struct: each with the member it sets, its type, range and doc.
// Registries of nested structs are composed with Nest, so one registry covers SystemOptions.
template <class Options>
class SettingsRegistry {
 public:
  struct Entry {
    SettingInfo info;
    std::function<double(const Options&)> get;
    std::function<void(Options*, double)> set;
  };

  SettingsRegistry& Bool(const std::string& key, bool Options::*member, const std::string& doc) {
    return Add(
        Info(SettingInfo::Type::kBool, key, 0, 1, doc),
        [member](const Options& o) { return o.*member ? 1.0 : 0.0; },
        [member](Options* o, double v) { o->*member = v != 0.0; });
  }
  // Any integer member (int, an unsigned seed); [min, max] is checked before the cast.
  template <class Integer>
  SettingsRegistry& Int(const std::string& key, Integer Options::*member, int min, int max,
                        const std::string& doc, const std::string& default_note = "") {
    static_assert(std::is_integral_v<Integer> && !std::is_same_v<Integer, bool>);
    SettingInfo info = Info(SettingInfo::Type::kInt, key, min, max, doc);
    info.default_note = default_note;
    return Add(
        info, [member](const Options& o) { return static_cast<double>(o.*member); },
        [member](Options* o, double v) { o->*member = static_cast<Integer>(v); });
  }
  // open: "(" excludes min, ")" excludes max, "()" both.
  SettingsRegistry& Real(const std::string& key, double Options::*member, double min, double max,
                         const std::string& doc, const std::string& open = "") {
    SettingInfo info = Info(SettingInfo::Type::kReal, key, min, max, doc);
    info.min_open = open.find('(') != std::string::npos;
    info.max_open = open.find(')') != std::string::npos;
    return Add(
        info, [member](const Options& o) { return o.*member; },
        [member](Options* o, double v) { o->*member = v; });
  }
  // A key whose member is not a plain integer, double or bool.
  SettingsRegistry& Add(SettingInfo info, std::function<double(const Options&)> get,
                        std::function<void(Options*, double)> set) {
    entries_.push_back({std::move(info), std::move(get), std::move(set)});
    return *this;
  }
  // The keys of a member struct's registry.
  template <class Inner>
  SettingsRegistry& Nest(Inner Options::*member, const SettingsRegistry<Inner>& inner) {
    for (const auto& e : inner.entries()) {
      Add(
          e.info, [member, get = e.get](const Options& o) { return get(o.*member); },
          [member, set = e.set](Options* o, double v) { set(&(o->*member), v); });
    }
    return *this;
  }

  static SettingInfo Info(SettingInfo::Type type, const std::string& key, double min, double max,
                          const std::string& doc) {
    SettingInfo info;
    info.type = type;
    info.key = key;
    info.min = min;
    info.max = max;
    info.doc = doc;
    return info;
  }

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* Find(const std::string& key) const {
    for (const auto& e : entries_) {
      if (e.info.key == key) return &e;
    }
    return nullptr;
  }
  // "Flow", "Mapping", ...: the namespaces with registered keys (strict).
  std::set<std::string> Namespaces() const {
    std::set<std::string> out;
    for (const auto& e : entries_) out.insert(e.info.key.substr(0, e.info.key.find('.')));
    return out;
  }
  // Sets `key` from a file value, type- and range-checked. Throws InputError naming the key.
  void Set(const Entry& entry, const SettingsValue& value, Options* options) const {
    entry.set(options, CheckedSettingValue(entry.info, value));
  }

 private:
  std::vector<Entry> entries_;
};

// Keys of ORB-SLAM3 settings files this project reads nowhere, accepted and ignored: whole
// namespaces ("Viewer") and single keys ("System.thFarPoints").
bool IsIgnoredOrbSlam3Key(const std::string& key);
const std::vector<std::string>& IgnoredOrbSlam3Namespaces();
const std::vector<std::string>& IgnoredOrbSlam3Keys();

}  // namespace abslam
