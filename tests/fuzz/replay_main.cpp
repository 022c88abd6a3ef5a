// The fuzz targets without libFuzzer: runs a target's LLVMFuzzerTestOneInput on every file named (folders are
// read through), as OSS-Fuzz replays a corpus. ctest runs each target over its committed seeds and regression
// inputs (tests/fuzz/seeds/<target>/, tests/fuzz/regressions/<target>/), so a finding once fixed stays fixed, under
// scripts/test --sanitize with the sanitizers watching.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

void replay(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  std::printf("replayed %s (%zu bytes)\n", file.c_str(), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  size_t count = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path p(argv[i]);
    if (!std::filesystem::exists(p)) {
      std::fprintf(stderr, "%s: no such file or folder\n", argv[i]);
      return 2;
    }
    if (!std::filesystem::is_directory(p)) {
      replay(p), ++count;
      continue;
    }
    for (const auto& e : std::filesystem::recursive_directory_iterator(p))
      if (e.is_regular_file() && e.path().filename() != ".gitkeep") replay(e.path()), ++count;
  }
  std::printf("%zu input(s) replayed without a crash\n", count);
  return 0;
}
