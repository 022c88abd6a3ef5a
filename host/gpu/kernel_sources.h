// The OpenCL C sources of kernels/, embedded at build time (cmake/embed_files.cmake), keyed by file name.
#pragma once
#include <map>
#include <string>

namespace envbake {
const std::map<std::string, std::string>& embeddedKernelSources();
}
