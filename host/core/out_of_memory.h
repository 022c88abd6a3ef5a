// Running out of memory, saying how much was asked for. Host allocations throw it from operator new, which
// out_of_memory.cpp replaces to record the size (otherwise as libstdc++'s: malloc, then the new-handler); device
// buffers throw it from ClRuntime::buffer. It is a std::bad_alloc, so code that handles that still does.
#pragma once
#include <cstddef>
#include <new>
#include <string>

namespace envbake {

// "1.50 GiB", "640 KiB", "12 bytes": formatBytes without allocating (for OutOfMemory), byteSize as a string.
void formatBytes(char* out, size_t n, size_t bytes);
std::string byteSize(size_t bytes);

class OutOfMemory : public std::bad_alloc {
 public:
  enum class Where { Host, Device };
  // `limit`, when known (> 0), is the most the allocator could give: the device's largest buffer, say.
  OutOfMemory(size_t bytes, Where where, size_t limit = 0) noexcept;
  size_t bytes() const noexcept { return bytes_; }
  const char* what() const noexcept override;

 private:
  size_t bytes_;
  char message_[200];  // formatted up front: no allocation once memory has run out
};

}  // namespace envbake
