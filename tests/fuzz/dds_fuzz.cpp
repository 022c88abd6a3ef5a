// Fuzzes the DDS reader (parseDds) and the decoding of what it accepts into cube levels (BC6H included).
#include "fuzz_input.h"
#include "io/dds_reader.h"
#include "io/gpu_texture_decode.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace envbake;
  const Bytes bytes(data, data + size);
  fuzz::refusalsAllowed([&] {
    const DdsFile d = parseDds(bytes, "fuzz.dds");
    decodeCubeLevels(d.texture);
  });
  return 0;
}
