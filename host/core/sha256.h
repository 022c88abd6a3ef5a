// SHA-256 content hashes (OpenSSL), as lowercase hex.
#pragma once
#include <cstddef>
#include <string>

namespace envbake {
std::string sha256File(const std::string& path);  // throws std::runtime_error naming the file
std::string sha256Bytes(const void* data, size_t size);
}  // namespace envbake
