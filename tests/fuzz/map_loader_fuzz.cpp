// Fuzzes map loading: the bytes as a file of each input format envbake takes (.exr, .hdr and .png by its own
// readers; .tif through OpenImageIO's module), read by loadMap with layout detection, sanitising and cube assembly
// behind it, then the statistics a bake computes first. The first byte picks the format's name and the layout asked
// for; the format itself is told by the bytes, as in a bake.
#include "core/map_stats.h"
#include "fuzz_input.h"
#include "io/map_loader.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // 2^18 texels: every seed (tests/data's 512x256 maps) fits, and a header the fuzzer grows is refused before it
  // costs more than 3 MiB a run.
  envbake::setInputTexelLimit(size_t(1) << 18);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace envbake;
  if (size < 1) return 0;
  static const char* names[] = {"map.exr", "map.hdr", "map.png", "map.tif"};
  static const InputLayout layouts[] = {InputLayout::Auto, InputLayout::Equirect, InputLayout::Cross,
                                        InputLayout::Strip};
  const std::string path = fuzz::asFile(names[data[0] & 3], fuzz::view(data + 1, size - 1));
  fuzz::refusalsAllowed([&] {
    LoadOptions options;
    options.layout = layouts[(data[0] >> 2) & 3];
    const LoadedMap m = loadMap(path, options);
    computeStats(m.image);
  });
  return 0;
}
