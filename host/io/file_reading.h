// Reading files so that every failure names the file and gives the operating system's reason (strerror), e.g.
// "maps/studio.hdr: cannot read: Permission denied", before any library that would say less is asked to.
#pragma once
#include <array>
#include <string>

namespace envbake {

// "" when path is a file this process can open for reading, else why not: the OS's reason, or "is a directory".
std::string unreadableReason(const std::string& path);
// The file's first 8 bytes (fewer when it is shorter, none when it cannot be read): enough to tell its format.
std::array<unsigned char, 8> fileHead(const std::string& path);
// The whole file; throws std::runtime_error "<path>: cannot read: <reason>".
std::string readFileBytes(const std::string& path);

}  // namespace envbake
