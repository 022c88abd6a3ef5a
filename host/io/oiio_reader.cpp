#include "io/oiio_reader.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace envbake {

namespace {

namespace fs = std::filesystem;

// Where the module may be, in order: beside the executable (the build tree's envbake), the installed library
// folder relative to it, and the build tree this binary came from (its tests and benchmarks).
std::vector<fs::path> modulePlaces() {
  std::vector<fs::path> places;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    places.push_back(exe.parent_path() / kOiioModuleFile);
    places.push_back(exe.parent_path() / ENVBAKE_OIIO_MODULE_FROM_BIN / kOiioModuleFile);
  }
  const fs::path built = fs::path(ENVBAKE_OIIO_MODULE_BUILD_DIR) / kOiioModuleFile;
  if (places.empty() || places.front().lexically_normal() != built.lexically_normal()) places.push_back(built);
  return places;
}

struct Module {
  OiioReadEntry read = nullptr;
  std::string why;  // why it did not load
};

Module loadModule() {
  Module m;
  for (const fs::path& p : modulePlaces()) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      m.why += (m.why.empty() ? "" : ", ") + p.string();
      continue;
    }
    void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      m.why = p.string() + " does not load: " + dlerror();
      return m;
    }
    if ((m.read = reinterpret_cast<OiioReadEntry>(dlsym(h, kOiioReadEntry)))) return m;
    m.why = p.string() + " has no " + kOiioReadEntry;
    return m;
  }
  m.why = std::string(kOiioModuleFile) + " is not installed (looked for " + m.why + ")";
  return m;
}

const Module& module() {
  static std::once_flag once;
  static Module m;
  std::call_once(once, [] { m = loadModule(); });
  return m;
}

}  // namespace

OiioImage readWithOpenImageIO(const std::string& path, OiioSizeCheck check) {
  const Module& m = module();
  if (!m.read)
    throw std::runtime_error(path + ": cannot read: it is not EXR, Radiance or PNG, and OpenImageIO, which reads the "
                             "other formats, is missing: " + m.why);
  OiioImage img;
  if (std::string err = m.read(path, check, img); !err.empty()) throw std::runtime_error(err);
  return img;
}

}  // namespace envbake
