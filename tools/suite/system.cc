#include "tools/suite/system.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <set>
#include <sstream>

#include "slam/util/atomic_file.h"
#include "slam/util/error.h"
#include "tools/suite/process.h"

namespace abslam::suite {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const fs::path& file, const std::string& key, const std::string& what) {
  throw InputError(file.string() + ": " + key + ": " + what + " (docs/systems.md)");
}

// A mapping's key as text; a list or mapping used as a key is bad input, not a crash.
std::string KeyName(const YAML::Node& key, const fs::path& file, const std::string& path) {
  if (!key.IsScalar()) Fail(file, path.empty() ? "(top level)" : path, "a key must be a name");
  return key.Scalar();
}

void OnlyKeys(const YAML::Node& node, const fs::path& file, const std::string& path,
              const std::set<std::string>& allowed) {
  if (!node.IsMap()) Fail(file, path.empty() ? "(top level)" : path, "expected a mapping");
  for (const auto& kv : node) {
    const std::string k = KeyName(kv.first, file, path);
    if (!allowed.count(k)) Fail(file, path.empty() ? k : path + "." + k, "unknown key");
  }
}

std::string Scalar(const YAML::Node& node, const fs::path& file, const std::string& key) {
  if (!node.IsScalar()) Fail(file, key, "expected a string");
  return node.as<std::string>();
}

double Number(const YAML::Node& node, const fs::path& file, const std::string& key) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(file, key, "expected a number");
  }
  if (!std::isfinite(v)) Fail(file, key, "expected a finite number");
  return v;
}

bool Bool(const YAML::Node& node, const fs::path& file, const std::string& key) {
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(file, key, "expected true or false");
  }
}

template <typename T>
T OneOf(const YAML::Node& node, const fs::path& file, const std::string& key,
        const std::vector<std::pair<std::string, T>>& choices) {
  const std::string v = Scalar(node, file, key);
  std::string names;
  for (const auto& [name, value] : choices) {
    if (v == name) return value;
    names += (names.empty() ? "" : " | ") + name;
  }
  Fail(file, key, "'" + v + "' is not one of " + names);
}

const std::map<std::string, std::string>& ProcessEnvironment() {
  static const std::map<std::string, std::string> env = [] {
    std::map<std::string, std::string> m;
    for (char** e = environ; e && *e; ++e) {
      const std::string kv(*e);
      const auto eq = kv.find('=');
      if (eq != std::string::npos) m[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    return m;
  }();
  return env;
}

// A settings value as `abslam run --settings` reads it: numbers as written, anything else a
// double-quoted string.
std::string SettingsScalar(const YAML::Node& node, const fs::path& file, const std::string& key) {
  if (!node.IsScalar()) Fail(file, key, "expected a number or a string, not a list or mapping");
  const std::string v = node.Scalar();
  static const std::regex kNumber("^[-+]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?$");
  if (std::regex_match(v, kNumber)) return v;
  std::string quoted = "\"";
  for (const char c : v) {
    if (c == '\n' || c == '\r' || c == '\0') Fail(file, key, "a value holds a line break");
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

int Repeats(const YAML::Node& node, const fs::path& file) {
  const double r = Number(node, file, "repeats");
  if (r < 1 || r > 1000 || r != std::floor(r)) {
    Fail(file, "repeats", "expected a whole number from 1 to 1000");
  }
  return static_cast<int>(r);
}

// A variant's `settings:` into s->settings.
void ParseVariantSettings(const YAML::Node& root, const fs::path& file, SystemSpec* s) {
  const YAML::Node settings = root["settings"];
  if (!settings) return;
  YAML::Node keys = settings;
  std::string where = "settings";
  if (settings.IsScalar()) {
    // A settings file: plain YAML, or ORB-SLAM3's with its "%YAML:1.0" first line.
    fs::path path = Scalar(settings, file, "settings");
    if (path.is_relative()) path = file.parent_path() / path;
    if (!fs::is_regular_file(path)) Fail(file, "settings", "'" + path.string() + "': no such file");
    std::string text = ReadFileToString(path);
    if (text.rfind("%YAML", 0) == 0) text = text.substr(std::min(text.size(), text.find('\n')));
    try {
      keys = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      Fail(file, "settings", path.string() + ": not valid YAML: " + e.what());
    }
    where = "settings (" + path.string() + ")";
    if (keys.IsNull()) return;
  }
  if (!keys.IsMap())
    Fail(file, where, "expected a mapping of settings keys, e.g. Flow.budget: 300");
  for (const auto& kv : keys) {
    const std::string k = KeyName(kv.first, file, where);
    static const std::regex kKey("^[A-Za-z][A-Za-z0-9_]*(\\.[A-Za-z0-9_]+)+$");
    if (!std::regex_match(k, kKey)) Fail(file, where + "." + k, "not a settings key");
    s->settings.emplace_back(k, SettingsScalar(kv.second, file, where + "." + k));
  }
}

// `builtin: orb|ab` with an optional `settings:`, a mapping of settings keys or the path of a
// settings file (relative to the system file), and an optional `repeats:`, the number of draws
// of its RANSAC seed. A variant runs like its mode, so the other keys of an external program's
// run do not apply to it.
void ParseVariant(const YAML::Node& root, const fs::path& file, SystemSpec* s) {
  for (const char* key :
       {"argv", "env", "output", "calibration", "timeout_s", "deterministic", "min_completion"}) {
    if (root[key]) {
      Fail(file, key,
           std::string("not with builtin: (a variant runs as abslam run --mode M "
                       "--deterministic)"));
    }
  }
  // The mode's own spec (deterministic, TUM output in seconds) under the variant's name.
  SystemSpec variant = *BuiltinSystem(
      OneOf<std::string>(root["builtin"], file, "builtin", {{"orb", "orb"}, {"ab", "ab"}}));
  variant.name = s->name;
  variant.description = s->description;
  variant.file = s->file;
  *s = std::move(variant);
  if (root["repeats"]) s->repeats = Repeats(root["repeats"], file);
  ParseVariantSettings(root, file, s);
  if (s->repeats > 1 && s->SetsSetting(kDrawnSetting)) {
    Fail(file, "repeats",
         std::string("the repeats of a variant draw ") + kDrawnSetting +
             " 0..N-1, so its settings must not set it");
  }
}

}  // namespace

bool SystemSpec::SetsSetting(const std::string& key) const {
  return std::any_of(settings.begin(), settings.end(),
                     [&](const auto& kv) { return kv.first == key; });
}

std::string SystemSpec::Label() const {
  if (!IsVariant() && builtin_mode == "orb") return "abslam orb (ORB-SLAM3-style)";
  if (!IsVariant() && builtin_mode == "ab") return "abslam ab";
  return description.empty() ? name : name + " (" + description + ")";
}

std::string RunSettingsText(const SystemSpec& system,
                            const std::vector<std::pair<std::string, std::string>>& first) {
  std::string text;
  for (const auto& [key, value] : first) {
    if (!system.SetsSetting(key)) text += key + ": " + value + "\n";
  }
  if (!system.settings.empty()) text += "# " + system.name + " (" + system.file.string() + ")\n";
  for (const auto& [key, value] : system.settings) text += key + ": " + value + "\n";
  return text.empty() ? text : "%YAML:1.0\n" + text;
}

std::optional<SystemSpec> BuiltinSystem(const std::string& name) {
  if (name != "orb" && name != "ab") return std::nullopt;
  SystemSpec s;
  s.name = name;
  s.builtin_mode = name;
  s.description = name == "orb" ? "abslam's ORB-SLAM3-style monocular baseline"
                                : "abslam's ORB + optical-flow monocular SLAM";
  s.deterministic = true;  // run --deterministic: same bytes every time
  s.output.format = OutputFormat::kTum;
  s.output.time_unit = TimeUnit::kS;
  return s;
}

const std::vector<std::string>& PlaceholderNames() {
  static const std::vector<std::string> names = {"seq_dir", "images_dir", "times_file",
                                                 "rgb_txt", "calib",      "out_dir",
                                                 "seed",    "repeat",     "euroc_dir"};
  return names;
}

std::string ExpandElement(const std::string& element, const PlaceholderValues* values,
                          const std::map<std::string, std::string>* environment,
                          const SystemSpec& system, const std::string& where) {
  const auto& env = environment ? *environment : ProcessEnvironment();
  const fs::path& file = system.file;
  std::string out;
  for (size_t i = 0; i < element.size();) {
    const char c = element[i];
    if (c == '$' && i + 1 < element.size() && element[i + 1] == '{') {
      const size_t end = element.find('}', i + 2);
      if (end == std::string::npos) Fail(file, where, "'${' without a closing '}'");
      const std::string var = element.substr(i + 2, end - i - 2);
      static const std::regex kVar("^[A-Za-z_][A-Za-z0-9_]*$");
      if (!std::regex_match(var, kVar)) Fail(file, where, "'${" + var + "}' is no variable name");
      const auto it = env.find(var);
      if (it == env.end()) {
        Fail(file, where,
             "environment variable " + var + " is not set (set it, or edit the system file)");
      }
      out += it->second;
      i = end + 1;
    } else if (c == '{') {
      const size_t end = element.find('}', i + 1);
      if (end == std::string::npos) Fail(file, where, "'{' without a closing '}'");
      const std::string name = element.substr(i + 1, end - i - 1);
      const auto& names = PlaceholderNames();
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        std::string known;
        for (const auto& n : names) known += (known.empty() ? "{" : ", {") + n + "}";
        Fail(file, where, "unknown placeholder {" + name + "} (known: " + known + ")");
      }
      if (values) {
        const auto it = values->find(name);
        if (it == values->end()) Fail(file, where, "{" + name + "} has no value for this input");
        out += it->second;
      }
      i = end + 1;
    } else {
      out += c;
      ++i;
    }
  }
  if (out.find('\n') != std::string::npos || out.find('\0') != std::string::npos ||
      out.find('\r') != std::string::npos) {
    Fail(file, where, "expands to a value holding a newline or NUL");
  }
  return out;
}

void ValidateSystem(const SystemSpec& s, const std::map<std::string, std::string>* environment) {
  if (s.IsBuiltin()) return;
  for (size_t i = 0; i < s.argv.size(); ++i) {
    ExpandElement(s.argv[i], nullptr, environment, s, "argv[" + std::to_string(i) + "]");
  }
  for (const auto& [k, v] : s.env) ExpandElement(v, nullptr, environment, s, "env." + k);
  // argv[0] may not use run placeholders: the program is known before any job.
  PlaceholderValues none;
  std::string program;
  try {
    program = ExpandElement(s.argv[0], &none, environment, s, "argv[0]");
  } catch (const InputError&) {
    Fail(s.file, "argv[0]", "the program may use ${VAR} but no {placeholder}");
  }
  const std::string found = FindOnPath(program);
  if (!fs::is_regular_file(found)) {
    Fail(s.file, "argv[0]", "'" + program + "': no such program");
  }
  if (::access(found.c_str(), X_OK) != 0) {
    Fail(s.file, "argv[0]", "'" + found + "' is not executable");
  }
}

std::vector<std::string> ExpandArgv(const SystemSpec& s, const PlaceholderValues& values) {
  std::vector<std::string> argv;
  for (size_t i = 0; i < s.argv.size(); ++i) {
    argv.push_back(
        ExpandElement(s.argv[i], &values, nullptr, s, "argv[" + std::to_string(i) + "]"));
  }
  argv[0] = FindOnPath(argv[0]);
  return argv;
}

std::map<std::string, std::string> ExpandEnv(const SystemSpec& s, const PlaceholderValues& values) {
  std::map<std::string, std::string> env;
  for (const auto& [k, v] : s.env) env[k] = ExpandElement(v, &values, nullptr, s, "env." + k);
  return env;
}

SystemSpec ParseSystemFile(const std::string& text, const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file.string() + ": not valid YAML: " + e.what());
  }
  OnlyKeys(root, file, "",
           {"name", "description", "builtin", "settings", "argv", "env", "output", "calibration",
            "timeout_s", "repeats", "deterministic", "min_completion"});
  SystemSpec s;
  s.file = file;
  if (!root["name"]) Fail(file, "name", "required key missing");
  s.name = Scalar(root["name"], file, "name");
  static const std::regex kName("^[A-Za-z0-9][A-Za-z0-9_.-]*$");
  if (!std::regex_match(s.name, kName)) {
    Fail(file, "name", "'" + s.name + "' must match [A-Za-z0-9][A-Za-z0-9_.-]*");
  }
  if (s.name == "orb" || s.name == "ab") Fail(file, "name", "'" + s.name + "' is a built-in mode");
  if (root["description"]) s.description = Scalar(root["description"], file, "description");
  if (root["builtin"]) {
    ParseVariant(root, file, &s);
    return s;
  }
  if (root["settings"]) {
    Fail(file, "settings",
         "only with builtin: (an external system takes its settings through its argv)");
  }
  const YAML::Node argv = root["argv"];
  if (!argv) Fail(file, "argv", "required key missing");
  if (!argv.IsSequence() || argv.size() == 0) {
    Fail(file, "argv", "expected a non-empty list of strings (executed directly, no shell)");
  }
  for (size_t i = 0; i < argv.size(); ++i) {
    s.argv.push_back(Scalar(argv[i], file, "argv[" + std::to_string(i) + "]"));
  }
  if (s.argv[0].empty()) Fail(file, "argv[0]", "empty program");
  if (const YAML::Node env = root["env"]) {
    if (!env.IsMap()) Fail(file, "env", "expected a mapping NAME: value");
    static const std::regex kVar("^[A-Za-z_][A-Za-z0-9_]*$");
    for (const auto& kv : env) {
      const std::string k = KeyName(kv.first, file, "env");
      if (!std::regex_match(k, kVar)) Fail(file, "env." + k, "not a variable name");
      s.env[k] = kv.second.IsNull() ? "" : Scalar(kv.second, file, "env." + k);
    }
  }
  const YAML::Node out = root["output"];
  if (!out) Fail(file, "output", "required key missing");
  OnlyKeys(out, file, "output", {"path", "format", "time_unit", "quaternion", "poses"});
  if (!out["path"]) Fail(file, "output.path", "required key missing");
  s.output.path = Scalar(out["path"], file, "output.path");
  if (s.output.path.empty() || fs::path(s.output.path).is_absolute() ||
      s.output.path.find("..") != std::string::npos) {
    Fail(file, "output.path", "expected a path relative to the run folder, without '..'");
  }
  if (out["format"]) {
    s.output.format = OneOf<OutputFormat>(out["format"], file, "output.format",
                                          {{"tum", OutputFormat::kTum},
                                           {"euroc_csv", OutputFormat::kEurocCsv},
                                           {"kitti_poses", OutputFormat::kKittiPoses}});
  }
  s.output.wxyz = s.output.format == OutputFormat::kEurocCsv;
  if (out["quaternion"]) {
    s.output.wxyz = OneOf<bool>(out["quaternion"], file, "output.quaternion",
                                {{"xyzw", false}, {"wxyz", true}});
  }
  if (out["time_unit"]) {
    s.output.time_unit = OneOf<TimeUnit>(out["time_unit"], file, "output.time_unit",
                                         {{"s", TimeUnit::kS},
                                          {"ms", TimeUnit::kMs},
                                          {"us", TimeUnit::kUs},
                                          {"ns", TimeUnit::kNs},
                                          {"auto", TimeUnit::kAuto}});
  }
  if (out["poses"]) {
    s.output.poses = OneOf<std::string>(out["poses"], file, "output.poses",
                                        {{"frames", "frames"}, {"keyframes", "keyframes"}});
  }
  if (const YAML::Node cal = root["calibration"]) {
    OnlyKeys(cal, file, "calibration", {"format"});
    if (cal["format"]) {
      s.calibration = OneOf<CalibrationFormat>(
          cal["format"], file, "calibration.format",
          {{"orbslam3", CalibrationFormat::kOrbSlam3}, {"dso", CalibrationFormat::kDso}});
    }
  }
  if (root["timeout_s"]) {
    s.timeout_s = Number(root["timeout_s"], file, "timeout_s");
    if (s.timeout_s <= 0) Fail(file, "timeout_s", "expected a positive number of seconds");
  }
  if (root["repeats"]) s.repeats = Repeats(root["repeats"], file);
  if (root["deterministic"]) s.deterministic = Bool(root["deterministic"], file, "deterministic");
  if (root["min_completion"]) {
    s.min_completion = Number(root["min_completion"], file, "min_completion");
    if (s.min_completion < 0 || s.min_completion > 1) {
      Fail(file, "min_completion", "expected a fraction from 0 to 1");
    }
  }
  return s;
}

SystemSpec LoadSystemFile(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw InputError(file.string() + ": no such system file");
  return ParseSystemFile(ReadFileToString(file), file);
}

std::vector<SystemSpec> ResolveSystems(const std::string& text, const fs::path& systems_dir,
                                       const std::string& flag,
                                       const SettingsCheck& check_settings) {
  std::vector<SystemSpec> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    item = item.substr(b, item.find_last_not_of(" \t") - b + 1);
    SystemSpec s;
    if (auto builtin = BuiltinSystem(item)) {
      s = *builtin;
    } else {
      fs::path file(item);
      const bool looks_like_path = item.find('/') != std::string::npos ||
                                   file.extension() == ".yaml" || file.extension() == ".yml";
      if (!looks_like_path) file = systems_dir / (item + ".yaml");
      if (!fs::is_regular_file(file)) {
        throw InputError(flag + ": unknown system '" + item + "' (expected orb, ab, a NAME with " +
                         (systems_dir / "NAME.yaml").string() + ", or the path of a system file)");
      }
      s = LoadSystemFile(file);
      ValidateSystem(s);
      if (s.IsVariant() && !s.settings.empty() && check_settings) {
        try {
          check_settings(RunSettingsText(s, {}));
        } catch (const InputError& e) {
          Fail(file, "settings", e.what());
        }
      }
    }
    const bool dup =
        std::any_of(out.begin(), out.end(), [&](const SystemSpec& o) { return o.name == s.name; });
    if (!dup) out.push_back(std::move(s));
  }
  if (out.empty()) throw InputError(flag + ": empty list (expected e.g. orb,ab)");
  return out;
}

}  // namespace abslam::suite
