// Output-path checks shared by the abslam subcommands: a folder the command will create must be
// creatable before any work starts (so a bad path is exit 2 and nothing is left half-made), and a
// std::filesystem::filesystem_error during the work becomes an InputError naming the path.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "slam/util/error.h"

namespace abslam::cli {

// Throws InputError naming `flag` and `dir` unless `dir` is a folder already or can be created:
// its nearest existing ancestor is a folder that this process may write into.
inline void RequireCreatableFolder(const std::filesystem::path& dir, const std::string& flag) {
  namespace fs = std::filesystem;
  const std::string name = flag + " " + dir.string();
  std::error_code ec;
  if (fs::is_directory(dir, ec)) {
    if (::access(dir.c_str(), W_OK | X_OK) != 0) throw InputError(name + ": folder not writable");
    return;
  }
  if (fs::exists(dir, ec)) throw InputError(name + ": exists and is not a folder");
  fs::path up = fs::absolute(dir, ec).lexically_normal();
  if (!up.has_filename()) up = up.parent_path();  // "a/b/" -> "a/b"
  while (true) {
    up = up.parent_path();
    if (fs::exists(up, ec)) break;
    if (up == up.root_path() || up.empty()) throw InputError(name + ": cannot be created");
  }
  if (!fs::is_directory(up, ec)) {
    throw InputError(name + ": cannot be created: '" + up.string() + "' is a file, not a folder");
  }
  if (::access(up.c_str(), W_OK | X_OK) != 0) {
    throw InputError(name + ": cannot be created: folder '" + up.string() + "' is not writable");
  }
}

// Runs `fn`; a filesystem_error escaping it (an output folder that vanished or turned read-only
// while the command ran) is rethrown as InputError naming the path and the system's reason.
template <typename Fn>
auto MapFilesystemErrors(const std::string& what, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const std::filesystem::filesystem_error& e) {
    std::string paths = e.path1().string();
    if (!e.path2().empty()) paths += " -> " + e.path2().string();
    throw InputError(what + ": " + (paths.empty() ? std::string("?") : paths) + ": " +
                     e.code().message());
  }
}

}  // namespace abslam::cli
