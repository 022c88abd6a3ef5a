// The solid-angle-weighted mean luminance of a map (docs/conventions.md):
//
//   mean Y = sum_t Y_t omega_t / sum_t omega_t
//
// over its texels t in storage order, omega_t the texel's exact solid angle (equirect: equirectRowSolidAngle of its
// row; cube: cubeTexelSolidAngle), summed in double precision. sum omega_t is 4 pi up to rounding.
// (host/core/map_stats.cpp's energy, the same integral, is summed row by row instead: see there.)
#pragma once
#include <cstddef>

#include "core/equirect_image.h"

namespace envbake {

struct SolidAngleSums {
  double energy = 0;  // sum Y_t omega_t: the integral of Y over the sphere
  double area = 0;    // sum omega_t
  double mean() const { return area > 0 ? energy / area : 0; }
};

// Over `count` texels: y(t) their luminance, omega(t) their solid angle.
template <class Y, class Omega>
SolidAngleSums solidAngleSums(size_t count, const Y& y, const Omega& omega) {
  SolidAngleSums s;
  for (size_t t = 0; t < count; ++t) {
    const double w = omega(t);
    s.energy += y(t) * w;
    s.area += w;
  }
  return s;
}

// Over an equirect image's texels, Y_t their luminance; clampNegative counts max(Y_t, 0) (as the CDF's weights do).
SolidAngleSums luminanceSums(const EquirectImage& img, bool clampNegative = false);
inline double meanLuminance(const EquirectImage& img) { return luminanceSums(img).mean(); }

}  // namespace envbake
