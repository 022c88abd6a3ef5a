// Google Benchmark timings of encoding one cube face as OpenEXR in memory (the specular chain's write stage). Not a
// test.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "io/exr_codec.h"

using namespace envbake;

// A smooth HDR face with some detail, so that ZIP has the work of a real level.
static std::vector<float> face(int n) {
  std::vector<float> rgb(size_t(n) * n * 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (int c = 0; c < 3; ++c)
        rgb[(size_t(y) * n + x) * 3 + c] = 0.5f + 4.0f * std::sin(0.05f * x * (c + 1)) * std::cos(0.03f * y) +
                                           0.01f * float((x * 7919 + y * 104729 + c) % 97);
  return rgb;
}

// A real face where ENVBAKE_BENCH_EXR names an RGB EXR (e.g. a baked level 0 face), else the made one.
static std::vector<float> benchFace(int& n) {
  const char* path = std::getenv("ENVBAKE_BENCH_EXR");
  if (!path) return face(n);
  int channels = 0;
  ExrImage im = readExrRgb(path, channels, {});
  n = im.width;
  return im.f;
}

// range(0): face size; range(1): the compression; range(2): 1 through encodeExr (ZIP and ZIPS by libdeflate), 0
// through OpenEXR alone (zlib).
static void BM_EncodeExrFace(benchmark::State& state) {
  int n = int(state.range(0));
  const std::vector<float> rgb = benchFace(n);
  ExrImageView v;
  v.width = v.height = n, v.names = {"R", "G", "B"}, v.sample = ExrSample::Half, v.data = rgb.data();
  v.compression = ExrCompression(state.range(1));
  const bool ours = state.range(2) != 0;
  size_t bytes = 0;
  for (auto _ : state) bytes = (ours ? encodeExr("bench.exr", v) : encodeExrThroughOpenExr("bench.exr", v)).size();
  state.SetLabel(std::to_string(n) + "^2 half RGB " + (ours ? "encodeExr" : "OpenEXR") + ", " +
                 std::to_string(bytes) + " bytes");
}
BENCHMARK(BM_EncodeExrFace)
    ->Args({256, int(ExrCompression::Zip), 1})
    ->Args({256, int(ExrCompression::Zip), 0})
    ->Args({256, int(ExrCompression::Zips), 1})
    ->Args({256, int(ExrCompression::Zips), 0})
    ->Args({256, int(ExrCompression::None), 0})
    ->Unit(benchmark::kMillisecond);
