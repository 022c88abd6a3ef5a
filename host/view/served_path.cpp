#include "view/served_path.h"

#include <system_error>

namespace envbake {

namespace fs = std::filesystem;

namespace {

// Plain components only: none empty or starting with '.', no absolute path, no NUL or backslash.
bool plainRelative(const std::string& relative) {
  if (relative.empty() || relative.front() == '/') return false;
  if (relative.find('\0') != std::string::npos || relative.find('\\') != std::string::npos) return false;
  size_t start = 0;
  while (start <= relative.size()) {
    const size_t end = std::min(relative.find('/', start), relative.size());
    const std::string part = relative.substr(start, end - start);
    if (part.empty() || part.front() == '.') return false;  // also ".", "..", the lock and temporary files
    start = end + 1;
  }
  return true;
}

// Whether `inner` is `outer` or lies below it (both canonical).
bool inside(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *o != *i) return false;
  return true;
}

}  // namespace

std::optional<fs::path> servedFile(const fs::path& root, const std::string& relative) {
  if (!plainRelative(relative)) return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::canonical(base / relative, ec);
  if (ec || !inside(base, file) || !fs::is_regular_file(file, ec)) return std::nullopt;
  return file;
}

}  // namespace envbake
