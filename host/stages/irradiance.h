// The diffuse products: the irradiance cube and SH9, with SH9's error measured against the cube.
//
// The irradiance texel value (1/pi) integral L max(0, n.l) dl is the split-sum GGX prefiltered radiance at
// alpha = 1: there D = 1/pi, so the lobe D max(0, n.l) is the cosine lobe and its integral is exactly 1. So the
// cube is made by the specular machinery (host/stages/specular.h): the bright texels summed exactly as points, and the
// remainder by quadrature over every texel of a 32^2-per-face pyramid level, exact to within that level's
// resolution (relRMSE about 0.01% measured on the real maps, bench/specular_sweep.cpp at alpha 1).
//
// SH9 (host/stages/sh9.h) is compared with the cube texel by texel: relative RMSE and worst texel of luminance, and the most
// negative value any channel reconstructs to. An optional Hann window, band l scaled by (1 + cos(pi l / w)) / 2
// (0 for l >= w), trades accuracy for non-negativity; `auto` takes the largest w (the least attenuation) whose
// reconstruction is nowhere negative on the cube's texels.
#pragma once
#include <string>

#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "batch/job_settings.h"
#include "gpu/opencl_runtime.h"
#include "stages/sh9.h"
#include "stages/specular.h"
#include "stages/specular_plan.h"

namespace envbake {

struct ShError {
  double rel_rmse = 0, max_rel_error = 0;  // luminance; worst texel relative to max(Y_cube, 1% of the mean)
  double most_negative = 0;                // the smallest channel value reconstructed (0 when none is negative)
  double mean = 0;                         // mean luminance of the cube, for scale
};

struct IrradianceResult {
  CubeMap cube;
  LevelPlan plan;  // the quadrature used
  int bright_texels = 0;
  Sh9 radiance{}, irradiance{};
  ShError sh_error;                   // unwindowed
  double window_cutoff = 0;           // 0: no window
  std::array<double, 3> window{1, 1, 1};
  ShError sh_error_windowed;          // with the window (equal to sh_error when there is none)
  double cube_ms = 0, sh_ms = 0;
  bool shared_preparation = false;    // filtered the specular chain's pyramid (bakeIrradiance's shared)
};

ShError compareSh9(const Sh9& e, const CubeMap& cube, const std::array<double, 3>& window = {1, 1, 1});
std::array<double, 3> hannWindow(double cutoff);

// native: the input cube, as for bakeSpecularChain (host/stages/specular.h). shared: the specular chain's prepared
// source, when the job bakes both: its pyramid holds a 32^2-per-face level of the same remainder, and its bright
// texels are split at the same threshold, so the irradiance pass reuses it instead of preparing its own (a second
// bright-texel split, level-0 resample and pyramid). It is used when irradianceCanShare says so.
IrradianceResult bakeIrradiance(ClRuntime& cl, const EquirectImage& img, const IrradianceSettings& s,
                                const CubeMap* native = nullptr, const SpecularSource* shared = nullptr);
bool irradianceCanShare(const SpecularSource& src);
// The pyramid level the irradiance quadrature reads: 32^2 texels a face.
constexpr int kIrradianceQuadratureFace = 32;

}  // namespace envbake
