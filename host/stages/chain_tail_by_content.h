// specular.levels: auto, the chain's tail cut by the map's content. A renderer that asks for a lod beyond a texture's
// last mip reads the last mip (GL, D3D, Vulkan and Metal clamp lod to the levels present), so a level k adds nothing
// over level K - 1 when level K - 1, read where level k's texels lie, is as close to level k's reference as the
// target asks. By the triangle inequality over level k's texels,
//
//   relRMSE(read(K - 1) at k, reference k) <= err_read(K - 1, k) + estimate_k,
//
// err_read the luminance relRMSE of the seamless bilinear read of level K - 1 at level k's texel centres
// (host/core/cube_sampling.h) against level k as baked, and estimate_k the rule's estimate of level k's own error
// (host/stages/specular_plan.h). The chain keeps the fewest levels K >= 1 such that every level k >= K meets
// err_read + estimate_k <= the error target; the search drops levels from the tail and stops at the first that
// cannot go. Level 0 always stays.
//
// The levels kept hold the roughness they held in the full chain, so a shader's lod is r (K_full - 1), clamped to
// the stored levels: the manifest says K_full (specular.levels_auto.full_count). Where a reader takes K from the mip
// count instead (an engine preset, the glTF light) the bake keeps the full chain (host/products/specular_product.cpp).
#pragma once
#include <vector>

#include "core/cube_map.h"

namespace envbake {

struct ChainTailTrial {
  int level = 0;      // the level dropped
  int read_from = 0;  // the last level kept, K - 1
  double read_error = 0, estimate = 0;
};

struct ChainTailChoice {
  int full_count = 0, stored = 0;
  double target = 0;
  std::vector<ChainTailTrial> trials;  // every (dropped level, last level) measured, in the search's order
  double ms = 0;
};

// err_read above: `stored` read at `wanted`'s texel centres, against `wanted`.
double readBackError(const CubeMap& stored, const CubeMap& wanted);

// levels and estimates: the full chain's levels and each level's estimated error (0 for level 0).
ChainTailChoice chooseChainTail(const std::vector<const CubeMap*>& levels, const std::vector<double>& estimates,
                                double target);

}  // namespace envbake
