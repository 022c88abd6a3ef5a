// Luminance statistics of an equirect map (docs/conventions.md): min / max / solid-angle-weighted mean luminance,
// max/mean and the dynamic range log10(max Y / min nonzero Y), plus the total energy (integral of Y over the sphere).
#pragma once
#include "core/equirect_image.h"

namespace envbake {

struct MapStats {
  double min_luminance = 0, max_luminance = 0, mean_luminance = 0;  // mean is solid-angle weighted
  double min_nonzero_luminance = 0;
  double max_over_mean = 0;
  double dynamic_range_log10 = 0;
  double energy = 0;  // integral of Y over the sphere (sum of Y * exact texel solid angle)
};

MapStats computeStats(const EquirectImage& img);

}  // namespace envbake
