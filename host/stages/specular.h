// Host driver of kernels/specular.cl: the GGX-prefiltered specular chain. Level 0 is the footprint-filtered
// environment (host/stages/resample.h); every level k >= 1 integrates the split-off bright texels exactly and the
// smooth remainder by filtered importance sampling or by quadrature over a pyramid level, as
// host/stages/specular_plan.h decides. host/reference/specular.cpp is the brute-force reference it is tested against.
#pragma once
#include <string>
#include <vector>

#include "stages/bright_texels.h"
#include "stages/cube_size_by_content.h"
#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "gpu/opencl_runtime.h"
#include "stages/resample.h"
#include "stages/specular_plan.h"

namespace envbake {

struct SpecularLevel {
  CubeMap cube;
  LevelPlan plan;
  double kernel_ms = 0;
};

struct SpecularChain {
  std::vector<SpecularLevel> levels;
  ResampleInfo resample;
  BrightSplitSummary bright;
  double pyramid_ms = 0;
  std::string level0_method;
};

// Number of levels from cubeSize down to minFaceSize (at least 1).
int specularLevelCount(int cubeSize, int minFaceSize);
// cube_size: auto: the largest power of two whose face-centre texels (2 / N radians) are not finer than the
// source's equator texels (2 pi / W): N <= W / pi, clamped to [1, kMaxCubeSize].
int autoCubeSize(int sourceWidth);

// native: the input cube, when the map came as one (host/io/map_loader.h) and is not rotated. Then level 0 is its
// exact box filter at any face size (host/stages/cube_resample.h) and the bright texels are its own texels: a cube input
// is never resampled through an equirect. Otherwise img is used.
SpecularChain bakeSpecularChain(ClRuntime& cl, const EquirectImage& img, int cubeSize,
                                const SpecularSettings& settings, const CubeMap* native = nullptr);

// The pieces of the chain, for tools that bake one level under several plans (bench/specular_sweep.cpp).
struct SpecularSource {
  int n0 = 0;
  BrightSplitSummary bright;
  CubeMap level0;
  ResampleInfo resample;
  double pyramid_ms = 0;
  std::vector<int> pyramid_sizes;
  std::vector<size_t> pyramid_offsets;
  cl::Buffer pyramid, offsets, bright_dir, bright_energy, bright_du, bright_dv;
  int bright_count = 0;
  // The bright texels again as 7 planes of bright_lanes floats (kernels/specular.cl bright_sum_lanes).
  cl::Buffer bright_lane_table;
  int bright_lanes = 0;
  std::string level0_method;  // how level 0 was made, in words
  CubeSizeChoice size_choice;   // cube_size: auto by content (face_size 0 when the size was given)
  CubeMap cap_level0;           // level 0 at the cap while the content search may still raise the size
  bool base_at_source = false;  // the base's texels are as fine as the source's (no finer base is taken from it)
  // An equirect source whose base is at its resolution, on the device as its own texels: the remainder (radiance
  // times keep, rgb per texel) and the yaw. FIS reads it where a lobe is narrower than a texel (kernels/specular.cl
  // equirect_texel). Else a 1-texel placeholder and source_width 0.
  cl::Buffer source_rem;
  int source_width = 0, source_height = 0;
  double source_yaw_deg = 0;
};
// The source's own resolution as a cube face size: the input cube's face, or the equirect's width / 4.
inline int sourceFaceSize(const EquirectImage& img, const CubeMap* native) {
  return native && native->size > 0 ? native->size : img.width / 4;
}
// minBase: the remainder base's face size at least (narrowLobeBaseSize, host/stages/specular_plan.h); 0: remainderBaseSize.
// search: cubeSize is the cap, and level 0 is cut to the size the map's content needs
// (host/stages/cube_size_by_content.h); src.n0 is that size. The remainder's base stays the cap's.
SpecularSource prepareSpecularSource(ClRuntime& cl, const EquirectImage& img, int cubeSize, double thresholdOverMean,
                                     size_t maxBright, const CubeMap* native = nullptr, int minBase = 0,
                                     const CubeSizeSearch* search = nullptr);
// cube_size: auto (host/stages/cube_size_by_content.h). The settings a chain of a content-sized cube is baked with:
// the cap's level count kept at a smaller size n0, except for a full chain (min_face_size 1), which follows it.
SpecularSettings contentChainSettings(const SpecularSettings& s, int capCount, int cap, int n0);
// The second half of the search: the chain at the size level 0 chose, its small levels checked against the same
// levels baked at the cap's sizes, the size doubled (and the chain baked again) until they pass or it is the cap.
void sizeChainByContent(ClRuntime& cl, const SpecularSettings& s, int count, int cap, SpecularSource& src,
                        SpecularChain& chain);
// Level 0 at face size n (a power of two not above the cap), cut from src.cap_level0; src.n0 becomes n.
void cutLevel0(SpecularSource& src, int n);
CubeMap bakeSpecularLevel(ClRuntime& cl, const SpecularSource& src, const LevelPlan& plan, double* kernelMs = nullptr);
// The source cut to its pyramid levels of faceSize and below, with the same bright texels: what a quadrature at
// faceSize reads (the irradiance pass, at 32), without the finer levels' memory (at 4096, about 2 GB). Empty
// (no pyramid) when the pyramid has no level of that size.
SpecularSource pyramidTail(ClRuntime& cl, const SpecularSource& src, int faceSize);
// The chain from a prepared source (what bakeSpecularChain does after prepareSpecularSource). Level 0 is moved out of
// src; the rest stays, so the bake keeps the source for the irradiance product, which filters the same pyramid
// (host/stages/irradiance.h).
SpecularChain bakeSpecularChain(ClRuntime& cl, SpecularSource& src, const SpecularSettings& settings);

}  // namespace envbake
