// Built OpenCL programs kept across runs, so that a bake does not pay the driver's build of each kernel file again.
//
// PoCL caches its compiled kernels too, but a clBuildProgram from source still preprocesses and hashes the source
// on every run: about 100 ms per kernel file on this 2-core machine, against 12 ms from the binary. A bake builds
// three to five files. The key is the sha256 of everything the binary depends on: platform, device, device and
// driver versions, build options and the full source text. A file holds a header line, the sha256 of the binary,
// and the binary; one that does not check out is ignored and rebuilt.
//
// Asking PoCL for a program's binary compiles every kernel in it once more (about 4.5 s for a bake's three files,
// measured on a bare cache), so a binary is stored only at the second build of the same key: the first run on a
// machine, a user's first try, costs what it did without the cache, and leaves a marker.
//
// The same folder keeps kernel results that depend on nothing but their settings and the device, under
// ClRuntime::resultCacheKey: the DFG table (host/products/dfg_product.cpp), stored at its first making.
//
// Folder: $ENVBAKE_CACHE_DIR, else $XDG_CACHE_HOME/envbake, else $HOME/.cache/envbake, with kernels/ below it.
// ENVBAKE_CACHE_DIR=off switches the cache off. Reads and writes are best effort: a folder that cannot be made or
// written costs the time saved, never the bake.
#pragma once
#include <optional>
#include <string>

namespace envbake {

// The kernel cache's folder, or nothing when switched off or when no folder is known.
std::optional<std::string> kernelCacheDir();
// The binary stored under key, or an empty string when there is none or it is damaged.
std::string readCachedProgram(const std::string& key);
// Stores binary under key, atomically; failures are ignored.
void writeCachedProgram(const std::string& key, const std::string& binary);
// Whether key was built before: true when its marker exists; else leaves the marker and returns false.
bool programSeenBefore(const std::string& key);

}  // namespace envbake
