// Box-downsizing an equirect by an integer factor: each output texel is the plain mean of factor x factor source
// texels (those share one row band, so the mean is also the solid-angle-weighted one up to the row's variation).
// A way to make small test and benchmark inputs from real maps; not a product.
#pragma once
#include "core/equirect_image.h"

namespace envbake {

EquirectImage boxDownsize(const EquirectImage& img, int factor);

}  // namespace envbake
