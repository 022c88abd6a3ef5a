// The viewer's page (host/view/web/: viewer.html and its scripts), embedded at build time (cmake/embed_files.cmake),
// keyed by file name.
#pragma once
#include <map>
#include <string>

namespace envbake {
const std::map<std::string, std::string>& embeddedWebAssets();
}
