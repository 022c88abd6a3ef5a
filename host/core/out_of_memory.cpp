#include "core/out_of_memory.h"

#include <cstdio>
#include <cstdlib>

namespace envbake {

void formatBytes(char* out, size_t n, size_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = double(bytes);
  int u = 0;
  while (v >= 1024 && u < 6) v /= 1024, ++u;
  if (u == 0) std::snprintf(out, n, "%zu bytes", bytes);
  else std::snprintf(out, n, "%.2f %s", v, units[u]);
}

std::string byteSize(size_t bytes) {
  char s[32];
  formatBytes(s, sizeof s, bytes);
  return s;
}

OutOfMemory::OutOfMemory(size_t bytes, Where where, size_t limit) noexcept : bytes_(bytes) {
  char asked[32], most[32];
  formatBytes(asked, sizeof asked, bytes);
  if (where == Where::Host) {
    std::snprintf(message_, sizeof message_,
                  "out of memory: an allocation of %s on the host failed (a smaller input or cube_size needs less)",
                  asked);
  } else if (limit > 0) {
    formatBytes(most, sizeof most, limit);
    std::snprintf(message_, sizeof message_,
                  "out of device memory: a buffer of %s does not fit (the device's largest buffer is %s; a smaller "
                  "input or cube_size needs less)",
                  asked, most);
  } else {
    std::snprintf(message_, sizeof message_,
                  "out of device memory: a buffer of %s could not be allocated (a smaller input or cube_size needs "
                  "less)",
                  asked);
  }
}

const char* OutOfMemory::what() const noexcept { return message_; }

}  // namespace envbake

// The replaceable allocation functions, as libstdc++ defines them except for the exception thrown: the whole
// unaligned family (plain, array, nothrow, sized delete), so that every one of them pairs malloc with free. Replacing
// only some would pair this new with another library's delete: AddressSanitizer reports that as a mismatch, and a
// runtime whose delete is not free would corrupt its heap. The aligned family stays libstdc++'s, whole.
void* operator new(std::size_t bytes) {
  const std::size_t n = bytes ? bytes : 1;
  for (;;) {
    if (void* p = std::malloc(n)) return p;
    std::new_handler handler = std::get_new_handler();
    if (!handler) throw envbake::OutOfMemory(bytes, envbake::OutOfMemory::Where::Host);
    handler();
  }
}

void* operator new[](std::size_t bytes) { return ::operator new(bytes); }

void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept {
  try {
    return ::operator new(bytes);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t bytes, const std::nothrow_t& tag) noexcept { return ::operator new(bytes, tag); }

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
