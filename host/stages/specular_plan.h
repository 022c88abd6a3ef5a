// How each specular level is integrated: the method, its sample count or quadrature size, and the bright-texel
// threshold, derived from the map's measured statistics, the level's lobe width and the error target.
// docs/accuracy.md ("Sample counts") documents the rule and the measurements behind it.
#pragma once
#include <string>
#include <vector>

#include "stages/bright_texels.h"
#include "core/equirect_image.h"
#include "batch/job_settings.h"
#include "batch/settings_enums.h"

namespace envbake {

// How one level is integrated: level 0 by the footprint filter when its alpha is 0 (the mirror), every other level
// (level 0 too where the roughness mapping gives it a lobe: Unreal) by FIS or quadrature.
// Window is the quadrature over a window of the level around R, coarser levels farther out
// (host/stages/specular_window.h).
enum class LevelMethod { Footprint, Fis, Quadrature, Window };
template <>
struct EnumNames<LevelMethod> {
  static constexpr std::array<EnumEntry<LevelMethod>, 4> entries{{{LevelMethod::Footprint, "footprint"},
                                                                  {LevelMethod::Fis, "fis"},
                                                                  {LevelMethod::Quadrature, "quadrature"},
                                                                  {LevelMethod::Window, "window"}}};
};

struct BrightSplitSummary {
  double threshold = 0, threshold_over_mean = 0, energy_fraction = 0, remainder_max_over_mean = 0, remainder_cv = 0;
  size_t texels = 0;
  double max_rho = 0;  // the largest bright texel's angular half-diagonal (kernels/specular.cl bright_sum's rho)
};

struct LevelPlan {
  int level = 0, face_size = 0;
  double roughness = 0, alpha = 0;
  LevelMethod method = LevelMethod::Footprint;
  int samples = 0;         // fis: draws per texel (before dropping those below the horizon)
  int quadrature_face_size = 0;  // quadrature, window: the (finest) pyramid level's face size
  double lod_bias = 0;     // FIS source lod bias (0 measured best: bench/specular_sweep.cpp)
  double estimated_error = 0;  // relative RMSE the rule expects
  std::string why;             // the rule's inputs, in words
};

// The bright-texel threshold (times the map's mean luminance) and the cap on their count.
double brightThresholdOverMean();
size_t maxBrightTexels();

// The face size of the remainder's pyramid base: the level-0 face size, but not below 32. The fits above were made
// with bases of 128 and 256; a base of the level-0 faces alone at tiny cubes is too coarse to integrate a lobe from
// (measured by envbake verify: cube 2, level 1 was 1.4% off with 512 draws on a 4-texel base), and a 32 base costs
// a resample of 6144 texels.
constexpr int kMinRemainderBase = 32;
inline int remainderBaseSize(int cubeSize) { return cubeSize > kMinRemainderBase ? cubeSize : kMinRemainderBase; }

// The remainder base an engine's narrow lobes need. A mapping that puts a level at a GGX alpha far below envbake's
// own (Unity's level 1 near 0.01, Filament's near 0.004 at K = 9) asks FIS and quadrature for a lobe narrower than a
// texel of an n0 base, which they blur: measured by envbake verify, Unity's level 1 of a 64 cube with an 8-degree sun
// was 119% off (relRMSE) on a 64 base. The base is made fine enough that its texel (2/base at a face centre) is at
// most a quarter of the narrowest lobe's alpha: base >= 4 / alpha, a power of two, at most the source's own
// resolution (sourceFace: the input cube's face, or the equirect's width / 4) and kMaxNarrowLobeBase. envbake's and
// gltf's mapping return remainderBaseSize(n0) unchanged.
constexpr int kMaxNarrowLobeBase = 1024;
int narrowLobeBaseSize(const SpecularSettings& s, int n0, int levelCount, int sourceFace);

// baseSize: the face size of the remainder pyramid's base (SpecularSource::pyramid_sizes.front()), the largest
// quadrature level there is.
// Each level's roughness and alpha are those of s.roughness_mapping (host/stages/roughness_mapping.h).
std::vector<LevelPlan> planSpecularLevels(int cubeSize, int levelCount, int baseSize,
                                          const BrightSplitSummary& bright, const SpecularSettings& s);

}  // namespace envbake
