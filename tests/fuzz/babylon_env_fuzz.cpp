// Fuzzes the Babylon.js .env reader (decodeBabylonEnv): its JSON manifest, the RGBD PNGs inside and the polynomial.
#include "fuzz_input.h"
#include "io/babylon_env_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace envbake;
  const Bytes bytes(data, data + size);
  fuzz::refusalsAllowed([&] { decodeBabylonEnv(bytes, "fuzz.env"); });
  return 0;
}
