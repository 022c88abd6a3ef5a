// preview.png: thumbnails of the baked levels and spheres lit by them (host/preview.h), for looking at.
#pragma once
#include "dfg.h"
#include "product.h"
#include "specular.h"

namespace envbake {

ProductResult bakePreviewProduct(const ProductContext& cx, const SpecularChain* chain, const CubeMap* irradiance,
                                 const DfgLut* dfg);

}  // namespace envbake
