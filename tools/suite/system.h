// SLAM systems as plug-ins of the suite (docs/systems.md): the built-in modes `orb` and `ab`,
// variants of them (a system file with `builtin:` and a settings overlay), and external programs
// described by a system file (systems/*.yaml). A system file is read strictly (unknown key =
// InputError naming the file and key) and checked before any job runs: an external system's
// placeholders are known, its ${VAR} are set and its program exists and is executable; a
// variant's settings keys are those `abslam run --settings` takes (SettingsCheck).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace abslam::suite {

enum class OutputFormat { kTum, kEurocCsv, kKittiPoses };
enum class TimeUnit { kS, kMs, kUs, kNs, kAuto };

struct SystemOutput {
  std::string path;  // relative to the run folder; may hold * and ? (the first match, by name)
  OutputFormat format = OutputFormat::kTum;
  TimeUnit time_unit = TimeUnit::kAuto;
  bool wxyz = false;             // quaternion order w first (euroc_csv defaults to it)
  std::string poses = "frames";  // frames | keyframes (recorded, shown in the report)
};

// How {calib} is made: the sequence's ORB-SLAM3 settings, or a DSO camera.txt written into the
// run folder next to a view of the images.
enum class CalibrationFormat { kOrbSlam3, kDso };

struct SystemSpec {
  std::string name;
  std::string description;
  std::filesystem::path file;  // the system file; empty for a built-in mode
  std::string builtin_mode;    // "orb" | "ab" for the built-in modes and their variants
  // A variant's settings overlay, in file order: key and value as `abslam run --settings`
  // reads them (values are YAML scalars, strings quoted). Empty for everything else.
  std::vector<std::pair<std::string, std::string>> settings;
  std::vector<std::string> argv;
  std::map<std::string, std::string> env;  // set in the child on top of the suite's environment
  SystemOutput output;
  CalibrationFormat calibration = CalibrationFormat::kOrbSlam3;
  double timeout_s = 900.0;
  // Runs per input. A variant's repeats are draws of its RANSAC seed: repeat r runs with
  // `Tracking.seed: r` (kDrawnSetting), as a deterministic run repeated alone gives the same bytes.
  int repeats = 1;
  bool deterministic = false;   // true: one run is enough (unless it is a variant with repeats)
  double min_completion = 0.1;  // below it a run is `too_few_poses`

  // The built-in modes and their variants run as `abslam run --mode M --deterministic`.
  bool IsBuiltin() const { return !builtin_mode.empty(); }
  // A variant of a built-in mode (a system file with `builtin:`).
  bool IsVariant() const { return IsBuiltin() && !file.empty(); }
  // Runs per input: `repeats` for a variant or a system that is not deterministic, else 1.
  int Runs() const { return IsVariant() || !deterministic ? repeats : 1; }
  // True when the variant's settings overlay sets `key`.
  bool SetsSetting(const std::string& key) const;
  // The column heading of the report: what the system is.
  std::string Label() const;
};

// The setting a variant's repeats draw: the seed of the two-view and PnP RANSAC steps.
inline constexpr const char* kDrawnSetting = "Tracking.seed";

// The built-in modes: "orb" (abslam's ORB-SLAM3-style baseline) and "ab" (ORB + optical flow).
std::optional<SystemSpec> BuiltinSystem(const std::string& name);

// Checks a variant's settings overlay, given as the text of a settings file, against the keys
// `abslam run --settings` takes; throws InputError naming the key. The suite library does not
// link the SLAM core, so the program that does (tools/abslam) passes it in.
using SettingsCheck = std::function<void(const std::string& settings_text)>;

// The settings file of one built-in run: "%YAML:1.0", then one `key: value` line for each of
// `first` whose key the overlay does not set, then the system's overlay. Empty when both are.
std::string RunSettingsText(const SystemSpec& system,
                            const std::vector<std::pair<std::string, std::string>>& first);

// Parses a system file. Throws InputError naming the file and the key.
SystemSpec ParseSystemFile(const std::string& text, const std::filesystem::path& file);
SystemSpec LoadSystemFile(const std::filesystem::path& file);

// "ab,orb,systems/dso.yaml,orbslam3-mono": built-in names, names of files in `systems_dir`
// (NAME.yaml) or paths. Each external system is checked (ValidateSystem). Throws InputError
// naming the item; duplicates are dropped, an empty list is an error. `flag` names the option
// in messages (--systems or --modes). A variant's overlay is checked with `check_settings`
// when one is given.
std::vector<SystemSpec> ResolveSystems(const std::string& text,
                                       const std::filesystem::path& systems_dir,
                                       const std::string& flag = "--systems",
                                       const SettingsCheck& check_settings = {});

// Values of the placeholders of one run. Every key is a placeholder name without braces.
using PlaceholderValues = std::map<std::string, std::string>;

// The placeholders argv and env may use.
const std::vector<std::string>& PlaceholderNames();

// Expands ${VAR} from `environment` (nullptr: the process environment) and {name} from
// `values` inside one element; the result stays one element. Throws InputError naming the
// system file and `where` (e.g. "argv[2]") for an unset variable, an unknown placeholder or a
// value holding a newline or NUL. With `values` null, placeholders are only checked by name.
std::string ExpandElement(const std::string& element, const PlaceholderValues* values,
                          const std::map<std::string, std::string>* environment,
                          const SystemSpec& system, const std::string& where);

// Checks argv and env (names, variables) and that argv[0] expands to an executable file (or a
// program found on PATH). Throws InputError naming the file and key.
void ValidateSystem(const SystemSpec& system,
                    const std::map<std::string, std::string>* environment = nullptr);

// argv and env of one run, expanded.
std::vector<std::string> ExpandArgv(const SystemSpec& system, const PlaceholderValues& values);
std::map<std::string, std::string> ExpandEnv(const SystemSpec& system,
                                             const PlaceholderValues& values);

}  // namespace abslam::suite
