// Google Benchmark timings of the level-0 resample on the OpenCL device (PoCL here). Not a test.
#include <benchmark/benchmark.h>

#include "gpu/opencl_runtime.h"
#include "stages/procedural.h"
#include "stages/resample.h"

using namespace envbake;

static void BM_ResampleSky(benchmark::State& state) {
  ClRuntime cl("auto");
  ProceduralSpec spec;
  spec.width = int(state.range(0));
  EquirectImage img = generateProcedural(cl, spec);
  const int n = int(state.range(1));
  resampleToCube(cl, img, n);  // builds the program once
  for (auto _ : state) benchmark::DoNotOptimize(resampleToCube(cl, img, n));
  state.SetLabel(std::to_string(spec.width) + "x" + std::to_string(spec.width / 2) + " -> " + std::to_string(n));
}
BENCHMARK(BM_ResampleSky)->Args({1024, 64})->Args({1024, 256})->Args({2048, 512})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
