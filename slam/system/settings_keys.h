// The project's settings keys: one SettingsRegistry per options struct, composed into the
// registry of SystemOptions that MakeSystemOptions sets a settings file through, and from which
// docs/settings.md (SettingsMarkdown) and `abslam run --print-settings` come.
//
// Adding a namespace (e.g. Loop.*): give the options struct a registry function in
// settings_keys.cc, among the tables (one row per key, one line per row; the comment above them
// gives the row forms), e.g.
//   SettingsRegistry<LoopOptions> LoopKeys() { return SettingsRegistry<LoopOptions>()
//       .Bool("Loop.enable", &LoopOptions::enable, "one line of doc"); }
// and Nest it into SystemKeys() (`.Nest(&SystemOptions::loop, LoopKeys())`). The namespace is
// then strict (an unknown Loop.* key is exit 2), and regenerating docs/settings.md
// (`abslam run --settings-doc > docs/settings.md`) documents it.
#pragma once

#include <string>

#include "slam/io/settings.h"
#include "slam/system/system.h"

namespace abslam {

const SettingsRegistry<SystemOptions>& SystemKeys();

// Applies the file's project keys to `options`: registered keys are set (type and range
// checked), ORB-SLAM3 keys this project does not use are ignored, an unknown key of a project
// namespace throws InputError naming it; keys of other namespaces are ignored with a warning.
void ApplyProjectKeys(const Settings& settings, SystemOptions* options);

// docs/settings.md: every key with its type, range, default and doc, by namespace.
std::string SettingsMarkdown();
// The resolved settings, one line per key: value and "file" or "default".
std::string ResolvedSettingsText(const SystemOptions& options, const Settings* settings);

}  // namespace abslam
