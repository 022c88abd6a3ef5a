// Fuzzes the KTX2 reader (parseKtx2) and the decoding of what it accepts into cube levels (BC6H included).
#include "fuzz_input.h"
#include "io/gpu_texture_decode.h"
#include "io/ktx2_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace envbake;
  const Bytes bytes(data, data + size);
  fuzz::refusalsAllowed([&] {
    const Ktx2File k = parseKtx2(bytes, "fuzz.ktx2");
    decodeCubeLevels(k.texture);
  });
  return 0;
}
