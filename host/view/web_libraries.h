// The system's JavaScript libraries that the viewer's page loads, found at run time so that envbake builds and
// bakes without them; only `envbake view` needs them:
//   three.js r111 (Debian's libjs-three, MIT): the WebGL renderer, cube textures and its EXRLoader;
//   pako 2 (Debian's node-pako, MIT and Zlib): the inflate behind EXRLoader's ZIP decoding, which three.js's
//   own zlib.js (examples/js/libs/inflate.min.js) is not packaged by Debian to do.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace envbake {

struct WebLibraryFile {
  std::string name;               // the page asks for /lib/<name>
  std::filesystem::path path;     // where it is on this machine
};

// Every file, from $ENVBAKE_THREE_JS (default /usr/share/javascript/three) and $ENVBAKE_PAKO_JS (default
// /usr/share/nodejs/pako). Throws std::runtime_error naming the missing file and the package to install.
std::vector<WebLibraryFile> findWebLibraries();

}  // namespace envbake
