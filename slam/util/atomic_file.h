// Atomic output: files and folders appear under their final name only when complete.
// A temporary sibling is written first, then renamed (rename(2) is atomic on one filesystem).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace abslam {

// Writes `content` to `path` through "<path>.tmp-<pid>" and a rename. Throws InputError when
// the folder is not writable.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& content);

// Calls `write(tmp_path)` with a temporary path in the same folder, then renames it onto `path`.
// On exception the temporary is removed and the exception propagates.
void WriteAtomicWith(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path&)>& write);

// Reads a whole file; throws InputError naming the file when it cannot be opened.
std::string ReadFileToString(const std::filesystem::path& path);

}  // namespace abslam
