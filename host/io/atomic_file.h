// Files appear complete or not at all: the bytes are written to a temporary name in the same folder and renamed
// over the final name once every byte is on its way to the disk. Every failure names the file and carries the
// operating system's reason (strerror), e.g. "out/job/manifest.json: cannot write: No space left on device".
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

namespace envbake {

// The temporary name for path: same folder, same extension.
std::string temporaryPathFor(const std::string& path);
// Writes bytes to temporaryPathFor(path) and renames it to path; on any failure removes the temporary file and
// throws std::runtime_error.
void writeFileAtomically(const std::string& path, std::string_view bytes);
// Creates dir and its parents; throws std::runtime_error "<dir>: cannot create the folder: <reason>".
void createFolder(const std::filesystem::path& dir);
// A std::filesystem error as envbake words I/O errors: "<path>: <what failed>: <reason>".
std::string ioErrorLine(const std::filesystem::filesystem_error& e);

// Text is just bytes; the name says what the caller writes.
inline void writeTextAtomically(const std::string& path, std::string_view text) { writeFileAtomically(path, text); }

}  // namespace envbake
