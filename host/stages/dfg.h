// Host driver of kernels/dfg.cl: the split-sum DFG lookup table, and its EXR and 16-bit PNG files.
//
// Layout (docs/conventions.md, "DFG LUT"): texel (i, j) of a size x size table holds n.v = (i + 0.5) / size along x and
// perceptual roughness r = (j + 0.5) / size along y, row 0 the smoothest; alpha = r^2. Single scatter stores
// (scale, bias) of Karis 2013, so that the prefiltered specular is multiplied by f0 * scale + bias; multiscatter
// (Filament) stores (bias, scale + bias), so that E = mix(dfg.r, dfg.g, f0) and the energy compensation is
// 1 + f0 (1 / dfg.g - 1). host/reference/dfg.cpp is the quadrature reference it is tested against.
#pragma once
#include <string>
#include <vector>

#include "gpu/opencl_runtime.h"

namespace envbake {

// How the kernel draws its half vectors (kernels/dfg.cl explains both).
enum class DfgSampling {
  VisibleNormals,  // Heitz 2018: every sample weighs G2 / G1(v) <= 1; the default
  HalfVectors,     // D(h) n.h, as Filament's DFV: converges badly at grazing n.v, kept for comparison
};
const char* dfgSamplingName(DfgSampling s);  // "ggx-vndf" | "ggx-half-vector" (for the manifest)

// Samples per texel. The max abs error over every texel of 16 x 16 and 32 x 32 tables against the reference
// (tests/dfg_test.cpp), with visible normals, falls as about 1 / N: 2.8e-3 at N = 256, 8.2e-4 at 1024, 3.2e-4 at
// 4096, 8.4e-5 at 16384 (half vectors: 2.4e-2 at 1024, 1.2e-2 at 4096). At 4096 it is about a half float's rounding
// near 1 (2.4e-4); a 128 x 128 table then takes 0.7 to 0.9 s on PoCL with two busy Xeon cores (0.15 s at 1024,
// 2.7 s at 16384): the time grows as size^2 * N.
constexpr int kDfgSamples = 4096;
constexpr int kDfgMaxSize = 4096;

struct DfgLut {
  int size = 0;
  bool multiscatter = false;
  int samples = 0;
  DfgSampling sampling = DfgSampling::VisibleNormals;
  std::vector<float> rg;  // size * size * 2, row-major, row 0 = roughness 0.5 / size, column 0 = n.v 0.5 / size
  double kernel_ms = 0;   // the device work and the read-back, not the program build (but a driver's compilation
                          // on a kernel's first launch, as PoCL's, falls inside)
  bool from_cache = false;  // read from an earlier run's result (host/gpu/program_cache.h): kernel_ms is 0
};

// Throws std::runtime_error when size is outside [1, kDfgMaxSize] or samples < 1.
DfgLut bakeDfgLut(ClRuntime& cl, int size, bool multiscatter, int samples = kDfgSamples,
                  DfgSampling sampling = DfgSampling::VisibleNormals);

// OpenEXR, 32-bit float, two channels named R and G; written atomically. Throws std::runtime_error naming the file.
void writeDfgExr(const std::string& path, const DfgLut& lut);
// 16-bit PNG, RGB with B = 0, each value round(clamp(v, 0, 1) * 65535); written atomically. Throws
// std::runtime_error naming the file.
void writeDfgPng16(const std::string& path, const DfgLut& lut);

}  // namespace envbake
