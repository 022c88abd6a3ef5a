#include "view/web_libraries.h"

#include <cstdlib>
#include <stdexcept>

namespace envbake {

namespace fs = std::filesystem;

namespace {

struct Library {
  const char* env;
  const char* defaultDir;
  const char* package;
  std::vector<std::pair<std::string, std::string>> files;  // name, path relative to the folder
};

const std::vector<Library>& libraries() {
  static const std::vector<Library> libs = {
      {"ENVBAKE_THREE_JS",
       "/usr/share/javascript/three",
       "libjs-three",
       {{"three.min.js", "build/three.min.js"}, {"EXRLoader.js", "examples/js/loaders/EXRLoader.js"}}},
      {"ENVBAKE_PAKO_JS", "/usr/share/nodejs/pako", "node-pako", {{"pako_inflate.min.js", "dist/pako_inflate.min.js"}}},
  };
  return libs;
}

}  // namespace

std::vector<WebLibraryFile> findWebLibraries() {
  std::vector<WebLibraryFile> out;
  for (const Library& lib : libraries()) {
    const char* env = std::getenv(lib.env);
    const fs::path dir = env && *env ? fs::path(env) : fs::path(lib.defaultDir);
    for (const auto& [name, relative] : lib.files) {
      std::error_code ec;
      if (!fs::is_regular_file(dir / relative, ec))
        throw std::runtime_error((dir / relative).string() + " is missing: the viewer needs Debian's " + lib.package +
                                 " (scripts/deps installs it; or set " + lib.env + " to its folder)");
      out.push_back({name, dir / relative});
    }
  }
  return out;
}

}  // namespace envbake
