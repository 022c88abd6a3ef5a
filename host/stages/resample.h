// Host driver of kernels/resample.cl: the level-0 cube, the equirect source integrated exactly over each cube
// texel's footprint (see the kernel file for the method). host/reference/resample.cpp is the brute-force
// reference it is tested against.
#pragma once
#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "gpu/opencl_runtime.h"

namespace envbake {

struct ResampleInfo {
  int refine = 1;                     // cells per side of a bright source texel
  int refine_dim = 1;                 // cells per side of any other source texel (> 1 when upsampling)
  size_t fine_texels = 0;             // source texels read at `refine` (luminance above kFineOverMean x mean)
  double max_solid_angle_error = 0;   // max |measured texel solid angle / exact - 1| (checks the clipping)
  double kernel_ms = 0;
  bool symmetric = false;             // by the map's symmetry: resample_footprint_symmetric
};

// Whether level 0 may use the equirect grid's symmetry (kernels/resample.cl): one texel's clipped areas serve its
// 16 (side) or 8 (polar) images. Use takes it wherever it holds; Ignore always clips every texel (for the tests).
enum class FootprintSymmetry { Use, Ignore };

// Source texels brighter than this many times the (solid-angle-weighted) mean luminance are read at the fine
// refinement: their misplaced area costs the most radiance. Not the bright-texel split's threshold
// (host/stages/specular_plan.cpp's kBrightOverMean, which rises when too many texels pass it), though both are 16.
constexpr double kFineOverMean = 16.0;

// Cells per side of a bright source texel: enough that a cell is at most a quarter of the smallest cube texel
// across and at most a degree wide (a multiple of the dim refinement).
int resampleRefinement(int sourceWidth, int faceSize);
// Cells per side of the other source texels: at most 2.5 smallest cube texels across and a degree wide.
int resampleDimRefinement(int sourceWidth, int faceSize);

CubeMap resampleToCube(ClRuntime& cl, const EquirectImage& src, int faceSize, ResampleInfo* info = nullptr);

// The same, and alongside it the cube of the remainder: each source texel t scaled by keep[t]
// (host/stages/bright_texels.h), integrated with the same clipped areas.
CubeMap resampleToCube(ClRuntime& cl, const EquirectImage& src, int faceSize, const std::vector<float>& keep,
                       CubeMap& remainder, ResampleInfo* info = nullptr,
                       FootprintSymmetry symmetry = FootprintSymmetry::Use);

}  // namespace envbake
