#include "slam/util/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <system_error>

#include "slam/util/error.h"

namespace abslam {
namespace fs = std::filesystem;

namespace {
fs::path TempSibling(const fs::path& path) {
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  return tmp;
}
}  // namespace

void WriteAtomicWith(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  const fs::path tmp = TempSibling(path);
  try {
    write(tmp);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw InputError("cannot write '" + path.string() + "': " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }
}

void WriteFileAtomic(const fs::path& path, const std::string& content) {
  WriteAtomicWith(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write '" + path.string() + "': folder not writable");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw InputError("cannot write '" + path.string() + "': write failed");
  });
}

std::string ReadFileToString(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open '" + path.string() + "': no such file or not readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace abslam
