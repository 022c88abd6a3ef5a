// Which file a viewer URL names inside a job folder: the one rule that keeps `envbake view` to the folders it was
// given. A request path is refused (nullopt) when it is empty, absolute, holds a NUL or a backslash, has an empty
// component or one that starts with '.' (".", "..", the job's .envbake.lock, an atomic write's temporary file), or
// names anything but a regular file: no directory is listed. The file is resolved
// through every symbolic link and must still lie inside the folder (itself resolved), so a link pointing out of it
// is refused too.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace envbake {

// root: a job folder; relative: the URL's path after the folder's prefix, already percent-decoded.
std::optional<std::filesystem::path> servedFile(const std::filesystem::path& root, const std::string& relative);

}  // namespace envbake
