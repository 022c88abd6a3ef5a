// preview.png: thumbnails of the baked levels and spheres lit by them (host/products/preview.h), for looking at.
#pragma once
#include "stages/dfg.h"
#include "products/product.h"
#include "stages/specular.h"

namespace envbake {

ProductResult bakePreviewProduct(const ProductContext& cx, const SpecularChain* chain, const CubeMap* irradiance,
                                 const DfgLut* dfg);

}  // namespace envbake
