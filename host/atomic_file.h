// Files appear complete or not at all: everything is written to a temporary name in the same folder and renamed
// over the final name once closed.
#pragma once
#include <functional>
#include <string>

namespace envbake {

// The temporary name for path: same folder, same extension (so format-by-extension writers still work).
std::string temporaryPathFor(const std::string& path);
// Calls write(tmp) and renames tmp to path; on any exception removes tmp and rethrows.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);
void writeTextAtomically(const std::string& path, const std::string& text);

}  // namespace envbake
