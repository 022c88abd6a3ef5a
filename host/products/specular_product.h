// The specular product: the GGX-prefiltered chain (host/stages/specular.h), its files in every format of the job
// (specular/m<k>_...), and its manifest section (the cube size and its rule, the bright-texel split, and per
// level its roughness, method, samples and error).
#pragma once
#include "products/product.h"
#include "stages/specular.h"

namespace envbake {

struct SpecularProduct {
  ProductResult result;
  SpecularSource source;  // what the irradiance product reuses of the prepared source (pyramidTail at 32)
  SpecularChain chain;    // the levels, which the preview shows
  CubeSizeChoice size_choice;  // cube_size: auto by content (face_size 0 when the job gave the size)
};

SpecularProduct bakeSpecularProduct(const ProductContext& cx);

}  // namespace envbake
