// Fuzzes the manifest reader that envbake verify and the up-to-date check use (readManifest), with what each reads
// from a manifest after it: the file entries' typed fields.
#include "batch/manifest.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace envbake;
  const std::string path = fuzz::asFile("manifest.json", fuzz::view(data, size));
  fuzz::refusalsAllowed([&] {
    const Manifest m = readManifest(path);
    for (const ManifestFile& f : m.files) manifestFile(f.json);
  });
  return 0;
}
