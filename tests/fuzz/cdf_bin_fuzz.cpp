// Fuzzes cdf.bin's reader (EnvironmentSampler::fromBinary) and then uses what it accepted: a reader that lets
// inconsistent tables through would crash the renderer that samples them, so each accepted file is sampled.
#include "fuzz_input.h"
#include "stages/cdf_sampler.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace envbake;
  const std::string path = fuzz::asFile("cdf.bin", fuzz::view(data, size));
  fuzz::refusalsAllowed([&] {
    const EnvironmentSampler s = EnvironmentSampler::fromBinary(path);
    for (double u : {0.0, 0.25, 0.5, 0.999999}) {
      const EnvironmentSampler::Sample a = s.sample(u, 1.0 - u);
      s.pdf(a.dir);
      if (s.hasAlias()) s.sampleAlias(u, 1.0 - u);
    }
  });
  return 0;
}
