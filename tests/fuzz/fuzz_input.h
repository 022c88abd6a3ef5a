// What every fuzz target shares: the fuzzer's bytes as a file (the readers under test take paths, as envbake does),
// and the rule that a reader may refuse an input only by throwing std::exception with a message. Anything else a
// target does (a crash, a leak, undefined behaviour, an allocation over libFuzzer's limit) is a finding.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace envbake::fuzz {

// A folder of this process's own under /dev/shm (memory, so each run costs no disk write), made once.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::path("/dev/shm") / ("envbake_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes bytes to scratch()/name and returns its path.
inline std::string asFile(const std::string& name, std::string_view bytes) {
  const std::filesystem::path p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
  return p.string();
}

inline std::string_view view(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs a reader on the input; an exception with a non-empty message is a refusal, which is what bad bytes should get.
template <class F>
void refusalsAllowed(F&& read) {
  try {
    read();
  } catch (const std::exception& e) {
    if (std::string_view(e.what()).empty()) __builtin_trap();  // a refusal must say why
  }
}

}  // namespace envbake::fuzz
