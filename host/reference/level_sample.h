// A sample of a cube level's texels that stands for the whole level, so that the relRMSE of a bake measured on it
// (docs/conventions.md "Error") estimates the level's own, even where a sun puts most of the error on a few texels.
//
// The level's texels fall into four strata: the bright ones (luminance above kBrightOverMean times the level's
// mean, the brightest first, at most half the subset), and of the rest the corners, the edges and the interior of
// the faces. The bright stratum is compared in full; the others on reference::texelSubset's texels that are not
// bright. A texel of stratum s, which holds N_s texels of which M_s are compared, stands for w = N_s / M_s of them:
//
//   relRMSE ~= sqrt(sum_t w_t (Y_t - T_t)^2 / sum_t w_t) / (sum_t w_t T_t / sum_t w_t).
//
// Without the bright stratum, a 600-texel subset of a 128^2 level with a sun's lobe in it reads 1.44%, 0.18% or
// 0.40% as it holds one lobe texel or none (the same bake, 600, 3000 and 12000 texels): one texel at 70 times the
// mean, 0.66% off, is most of the error of a subset that holds it and nothing of one that does not.
//
// The bright stratum is drawn from the float level the bake made, and the manifest lists it per level
// (`sample_bright_texels`, brightest first, at most kVerifySubsets[1] / 2), so that every file of the level, stored in
// any encoding and even tampered with, is compared on the same texels, and a bake's storage error recorded on verify's
// subsets (host/products/storage_error.h) is the storage error on exactly the texels verify compares. A subset of s
// texels takes the first s / 2 of the list.
#pragma once
#include <cstddef>
#include <vector>

#include "core/cube_map.h"
#include "core/luminance_error.h"
#include "reference/specular.h"

namespace envbake::reference {

inline constexpr double kBrightOverMean = 4.0;

struct LevelSample {
  std::vector<TexelId> ids;
  std::vector<double> weight;  // the level's texels each stands for (1 for the bright ones, and where every texel is)
};

// The bright stratum of a level: its texels above kBrightOverMean times its mean luminance, brightest first, at most
// `most`; as indices (face * n + j) * n + i.
std::vector<int> brightTexels(const CubeMap& level, size_t most);
// The sample of a face-size n level for about `subset` texels, with the given bright stratum (of which the first
// subset / 2 are taken); every texel, weight 1, when n <= allBelow.
LevelSample levelSample(int n, const std::vector<int>& bright, size_t subset, int allBelow = 16);
// The same with the bright stratum drawn from `level`.
LevelSample levelSample(const CubeMap& level, size_t subset, int allBelow = 16);

// The baked level's luminance error at the sample's texels against their reference values, each weighted.
TexelErrors compareTexels(const CubeMap& baked, const LevelSample& sample,
                          const std::vector<std::array<double, 3>>& truth);

}  // namespace envbake::reference
