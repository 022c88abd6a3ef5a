// The DFG product: the split-sum DFG lookup table (host/stages/dfg.h) as dfg/dfg.exr (float RG) and dfg/dfg.png (16-bit),
// and its manifest section (channels, layout, runtime formula, sampling, error). The table depends on no input, so
// a batch computes it once per size and variant.
#pragma once
#include "stages/dfg.h"
#include "products/product.h"

namespace envbake {

struct DfgProduct {
  ProductResult result;
  DfgLut lut;  // for the preview's spheres
};

DfgProduct bakeDfgProduct(const ProductContext& cx);

}  // namespace envbake
