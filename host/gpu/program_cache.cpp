#include "gpu/program_cache.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/sha256.h"
#include "io/atomic_file.h"

namespace envbake {

namespace {
constexpr const char* kHeader = "envbake-cl-program 1\n";

std::string pathFor(const std::string& dir, const std::string& key) { return dir + "/" + key + ".bin"; }
}  // namespace

std::optional<std::string> kernelCacheDir() {
  std::string base;
  if (const char* d = std::getenv("ENVBAKE_CACHE_DIR"); d && *d) {
    if (std::string(d) == "off") return std::nullopt;
    base = d;
  } else if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) {
    base = std::string(x) + "/envbake";
  } else if (const char* h = std::getenv("HOME"); h && *h) {
    base = std::string(h) + "/.cache/envbake";
  } else {
    return std::nullopt;
  }
  return base + "/kernels";
}

std::string readCachedProgram(const std::string& key) {
  const std::optional<std::string> dir = kernelCacheDir();
  if (!dir) return {};
  std::ifstream in(pathFor(*dir, key), std::ios::binary);
  if (!in) return {};
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t header = std::char_traits<char>::length(kHeader), hash = 65;  // 64 hex digits and a newline
  if (all.size() <= header + hash || all.compare(0, header, kHeader) != 0) return {};
  std::string binary = all.substr(header + hash);
  if (all.compare(header, 64, sha256Bytes(binary.data(), binary.size())) != 0) return {};
  return binary;
}

bool programSeenBefore(const std::string& key) {
  const std::optional<std::string> dir = kernelCacheDir();
  if (!dir) return false;
  const std::string marker = *dir + "/" + key + ".seen";
  std::error_code ec;
  if (std::filesystem::exists(marker, ec)) return true;
  try {
    std::filesystem::create_directories(*dir, ec);
    writeFileAtomically(marker, "");
  } catch (const std::exception&) {
  }
  return false;
}

void writeCachedProgram(const std::string& key, const std::string& binary) {
  const std::optional<std::string> dir = kernelCacheDir();
  if (!dir || binary.empty()) return;
  try {
    std::error_code ec;
    std::filesystem::create_directories(*dir, ec);
    writeFileAtomically(pathFor(*dir, key), kHeader + sha256Bytes(binary.data(), binary.size()) + "\n" + binary);
  } catch (const std::exception&) {
    // A cache that cannot be written costs only the time it would have saved.
  }
}

}  // namespace envbake
