// The CDF product: importance-sampling tables of the environment for path tracers (host/stages/cdf.h), as cdf/cdf.bin (all
// arrays, self-describing) and one OpenEXR file per array, and the manifest section saying how to sample them.
#pragma once
#include "products/product.h"

namespace envbake {

ProductResult bakeCdfProduct(const ProductContext& cx);

}  // namespace envbake
