// What this binary was built from: the version (CMakeLists.txt's project version, as ENVBAKE_VERSION) and the git
// commit (cmake/build_info.cmake, "-dirty" when tracked files had uncommitted changes, "unknown" outside git).
#pragma once

namespace envbake {

const char* buildCommit();

}  // namespace envbake
