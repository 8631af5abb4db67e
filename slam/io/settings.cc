#include "slam/io/settings.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <set>
#include <sstream>

#include "slam/io/sequence.h"
#include "slam/util/atomic_file.h"
#include "slam/util/error.h"

namespace abslam {
namespace fs = std::filesystem;

namespace {

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Typed access to the top-level keys of one settings file; errors name the file and the key.
class KeyReader {
 public:
  KeyReader(const fs::path& path, const cv::FileNode& root) : path_(path.string()), root_(root) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(path_ + ": " + key + ": " + what);
  }
  bool Has(const std::string& key) const { return !root_[key].empty() && !root_[key].isNone(); }

  // ORB-SLAM3 aborts when an integer key holds a real (or the reverse): so do we.
  std::optional<int> Int(const std::string& key) const {
    const cv::FileNode node = root_[key];
    if (node.empty() || node.isNone()) return std::nullopt;
    if (!node.isInt()) Fail(key, "expected an integer");
    return static_cast<int>(node);
  }
  std::optional<double> StrictReal(const std::string& key) const {
    const cv::FileNode node = root_[key];
    if (node.empty() || node.isNone()) return std::nullopt;
    if (!node.isReal()) Fail(key, "expected a real number (e.g. 1.2)");
    const double value = static_cast<double>(node);
    if (!std::isfinite(value)) Fail(key, "expected a finite number");
    return value;
  }
  // Intrinsics and distortion: a real, or an integer (exact; ORB-SLAM3 itself would refuse it).
  std::optional<double> Real(const std::string& key) const {
    const cv::FileNode node = root_[key];
    if (node.empty() || node.isNone()) return std::nullopt;
    if (node.isInt()) {
      spdlog::warn("{}: {}: integer where ORB-SLAM3 expects a real (write {}.0)", path_, key,
                   static_cast<int>(node));
      return static_cast<double>(static_cast<int>(node));
    }
    if (!node.isReal()) Fail(key, "expected a real number");
    const double value = static_cast<double>(node);
    if (!std::isfinite(value)) Fail(key, "expected a finite number");
    return value;
  }
  double RequiredReal(const std::string& key) const {
    const std::optional<double> value = Real(key);
    if (!value) Fail(key, "missing (required with the other camera keys)");
    return *value;
  }
  std::optional<std::string> String(const std::string& key) const {
    const cv::FileNode node = root_[key];
    if (node.empty() || node.isNone()) return std::nullopt;
    if (!node.isString()) Fail(key, "expected a string");
    return static_cast<std::string>(node);
  }

 private:
  std::string path_;
  cv::FileNode root_;
};

// Camera{1}.fx/fy/cx/cy, distortion and size. `prefix` is "Camera1." (v1.0) or "Camera." (legacy).
// KannalaBrandt8 (`fisheye`): k1..k4 of the equidistant model, all four required.
std::optional<PinholeCamera> ReadCamera(const KeyReader& keys, const std::string& prefix,
                                        bool legacy, bool fisheye) {
  const char* intrinsics[] = {"fx", "fy", "cx", "cy"};
  bool any = false;
  for (const char* k : intrinsics) any = any || keys.Has(prefix + k);
  if (!any) return std::nullopt;
  PinholeCamera camera;
  camera.fx = keys.RequiredReal(prefix + "fx");
  camera.fy = keys.RequiredReal(prefix + "fy");
  camera.cx = keys.RequiredReal(prefix + "cx");
  camera.cy = keys.RequiredReal(prefix + "cy");
  if (camera.fx <= 0) keys.Fail(prefix + "fx", "must be > 0");
  if (camera.fy <= 0) keys.Fail(prefix + "fy", "must be > 0");
  // Legacy files always carry k1 k2 p1 p2; v1.0 files carry them when the lens is distorted.
  if (fisheye) {
    camera.model = DistortionModel::kEquidistant;
    for (int i = 0; i < 4; ++i)
      camera.dist[i] = keys.RequiredReal(prefix + "k" + std::to_string(i + 1));
  } else if (legacy || keys.Has(prefix + "k1")) {
    camera.dist[0] = keys.RequiredReal(prefix + "k1");
    camera.dist[1] = keys.RequiredReal(prefix + "k2");
    camera.dist[2] = keys.RequiredReal(prefix + "p1");
    camera.dist[3] = keys.RequiredReal(prefix + "p2");
    camera.dist[4] = keys.Real(prefix + "k3").value_or(0.0);
  }
  const std::optional<int> width = keys.Int("Camera.width");
  const std::optional<int> height = keys.Int("Camera.height");
  if (width && (*width <= 0 || *width > 100000))
    keys.Fail("Camera.width", "must be in [1, 100000]");
  if (height && (*height <= 0 || *height > 100000)) {
    keys.Fail("Camera.height", "must be in [1, 100000]");
  }
  camera.width = width.value_or(0);
  camera.height = height.value_or(0);
  return camera;
}

void ReadExtractor(const KeyReader& keys, const cv::FileNode& root, Settings* settings) {
  static const std::set<std::string> kKnown = {"ORBextractor.nFeatures", "ORBextractor.scaleFactor",
                                               "ORBextractor.nLevels", "ORBextractor.iniThFAST",
                                               "ORBextractor.minThFAST"};
  for (const cv::FileNode& node : root) {
    const std::string name = node.name();
    if (StartsWith(name, "ORBextractor.") && !kKnown.count(name)) {
      keys.Fail(name, "unknown key (known: nFeatures, scaleFactor, nLevels, iniThFAST, minThFAST)");
    }
  }
  settings->n_features = keys.Int("ORBextractor.nFeatures");
  settings->scale_factor = keys.StrictReal("ORBextractor.scaleFactor");
  settings->n_levels = keys.Int("ORBextractor.nLevels");
  settings->ini_th_fast = keys.Int("ORBextractor.iniThFAST");
  settings->min_th_fast = keys.Int("ORBextractor.minThFAST");
}

// Every top-level key but the ones read above, as a typed value for the registry's owner.
void ReadProjectKeys(const cv::FileNode& root, Settings* settings) {
  for (const cv::FileNode& node : root) {
    const std::string name = node.name();
    if (name == "File.version" || StartsWith(name, "Camera") || StartsWith(name, "ORBextractor."))
      continue;
    SettingsValue value;
    if (node.isInt()) {
      value.type = SettingsValue::Type::kInt;
      value.int_value = static_cast<int>(node);
      value.real_value = value.int_value;
    } else if (node.isReal()) {
      value.type = SettingsValue::Type::kReal;
      value.real_value = static_cast<double>(node);
    } else if (node.isString()) {
      value.type = SettingsValue::Type::kString;
      value.string_value = static_cast<std::string>(node);
    } else {
      value.type = SettingsValue::Type::kOther;
    }
    settings->project_keys[name] = value;
  }
}

Settings ReadSettings(const fs::path& path, const cv::FileNode& root) {
  const KeyReader keys(path, root);
  Settings settings;
  const std::optional<std::string> version =
      keys.Has("File.version") ? keys.String("File.version") : std::nullopt;
  if (version && *version != "1.0") keys.Fail("File.version", "expected \"1.0\"");
  const bool legacy = !version;
  const std::optional<std::string> type = keys.String("Camera.type");
  if (type && *type != "PinHole" && *type != "Rectified" && *type != "KannalaBrandt8") {
    keys.Fail("Camera.type",
              "\"" + *type + "\" is not supported (expected \"PinHole\" or \"KannalaBrandt8\")");
  }
  for (const char* k : {"Camera.newWidth", "Camera.newHeight"}) {
    if (keys.Has(k)) keys.Fail(k, "image resizing is not supported; remove the key");
  }
  settings.camera =
      ReadCamera(keys, legacy ? "Camera." : "Camera1.", legacy, type && *type == "KannalaBrandt8");
  // Camera.fps: an integer in ORB-SLAM3 v1.0; ORB-SLAM2-era files write 30.0, so both pass.
  if (keys.Has("Camera.fps")) {
    const cv::FileNode node = root["Camera.fps"];
    if (!node.isInt() && !node.isReal()) keys.Fail("Camera.fps", "expected a number");
    const double fps = static_cast<double>(node);
    if (!std::isfinite(fps) || fps < 0) keys.Fail("Camera.fps", "expected a number >= 0");
    if (fps > 0) settings.fps = fps;  // 0 means "unknown" in legacy files
  }
  if (const auto rgb = keys.Int("Camera.RGB")) {
    if (*rgb != 0 && *rgb != 1) keys.Fail("Camera.RGB", "expected 0 (BGR) or 1 (RGB)");
    settings.rgb = *rgb == 1;
  }
  ReadExtractor(keys, root, &settings);
  ReadProjectKeys(root, &settings);
  OrbExtractorOptions options;
  settings.ApplyTo(&options);
  try {
    options.Check();
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  return settings;
}

std::string Number(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string SettingInfo::Range() const {
  if (type == Type::kBool) return "0 or 1";
  const bool lo = min > kNoMin && min != std::numeric_limits<int>::min();
  const bool hi = max < kNoMax && max != std::numeric_limits<int>::max();
  if (lo && hi) {
    return (min_open ? "(" : "[") + Number(min) + ", " + Number(max) + (max_open ? ")" : "]");
  }
  if (lo) return (min_open ? "> " : ">= ") + Number(min);
  if (hi) return (max_open ? "< " : "<= ") + Number(max);
  return "any";
}

std::string SettingInfo::Format(double value) const {
  if (type == Type::kReal) {
    std::ostringstream s;
    s << value;
    return s.str();
  }
  return Number(value);
}

double CheckedSettingValue(const SettingInfo& info, const SettingsValue& value) {
  const std::string& key = info.key;
  double v = 0.0;
  switch (info.type) {
    case SettingInfo::Type::kBool:
    case SettingInfo::Type::kInt:
      Require(value.type == SettingsValue::Type::kInt, key + ": expected an integer");
      v = value.int_value;
      break;
    case SettingInfo::Type::kReal:
      Require(value.type == SettingsValue::Type::kInt || value.type == SettingsValue::Type::kReal,
              key + ": expected a number");
      v = value.type == SettingsValue::Type::kInt ? value.int_value : value.real_value;
      Require(std::isfinite(v), key + ": expected a finite number");
      break;
  }
  const bool below = info.min_open ? !(v > info.min) : !(v >= info.min);
  const bool above = info.max_open ? !(v < info.max) : !(v <= info.max);
  if (below || above) {
    const std::string range = info.Range();
    const std::string in = range[0] == '[' || range[0] == '(' ? "in " : "";
    const std::string what = info.type == SettingInfo::Type::kBool  ? "0 or 1"
                             : info.type == SettingInfo::Type::kInt ? "an integer " + in + range
                                                                    : "a number " + in + range;
    throw InputError(key + ": expected " + what + ", got " + info.Format(v));
  }
  return v;
}

const std::vector<std::string>& IgnoredOrbSlam3Namespaces() {
  static const std::vector<std::string> kNamespaces = {"Viewer", "IMU", "Stereo", "RGBD"};
  return kNamespaces;
}

const std::vector<std::string>& IgnoredOrbSlam3Keys() {
  static const std::vector<std::string> kKeys = {"System.LoadAtlasFromFile",
                                                 "System.SaveAtlasToFile", "System.thFarPoints",
                                                 "ThDepth", "DepthMapFactor"};
  return kKeys;
}

bool IsIgnoredOrbSlam3Key(const std::string& key) {
  for (const std::string& k : IgnoredOrbSlam3Keys()) {
    if (key == k) return true;
  }
  const std::string ns = key.substr(0, key.find('.'));
  for (const std::string& n : IgnoredOrbSlam3Namespaces()) {
    if (ns == n && key.size() > ns.size()) return true;
  }
  return false;
}

void Settings::ApplyTo(OrbExtractorOptions* options) const {
  if (n_features) options->n_features = *n_features;
  if (scale_factor) options->scale_factor = *scale_factor;
  if (n_levels) options->n_levels = *n_levels;
  if (ini_th_fast) options->ini_th_fast = *ini_th_fast;
  if (min_th_fast) options->min_th_fast = *min_th_fast;
}

void Settings::ApplyTo(Sequence* sequence) const {
  if (camera) {
    PinholeCamera merged = *camera;
    if (merged.width <= 0 || merged.height <= 0) {
      merged.width = sequence->camera.width;
      merged.height = sequence->camera.height;
    }
    sequence->camera = merged;
  }
  if (fps) sequence->fps = *fps;
  if (rgb) sequence->rgb = *rgb;
}

Settings LoadSettings(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError("'" + path.string() + "': no such settings file");
  }
  // OpenCV's YAML reader wants the `%YAML:1.0` line ORB-SLAM3's files start with; a plain YAML
  // file of a few override keys gets it added in memory.
  std::string text = ReadFileToString(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(path.string() + ": empty settings file (expected YAML keys)");
  }
  if (text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n" + text;
  cv::FileStorage storage;
  try {
    storage.open(text,
                 cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": malformed YAML (" + e.err + ")");
  }
  if (!storage.isOpened()) throw InputError(path.string() + ": cannot be read as YAML");
  try {
    return ReadSettings(path, storage.root());
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": malformed YAML (" + e.err + ")");
  }
}

}  // namespace abslam
