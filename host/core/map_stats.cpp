#include "core/map_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/conventions.h"

namespace envbake {

MapStats computeStats(const EquirectImage& img) {
  MapStats s;
  double minY = std::numeric_limits<double>::infinity(), maxY = 0, minNZ = std::numeric_limits<double>::infinity();
  double energy = 0;
  for (int j = 0; j < img.height; ++j) {
    const double w = equirectRowSolidAngle(j, img.width, img.height);
    double row = 0;
    for (int i = 0; i < img.width; ++i) {
      const float* p = img.at(i, j);
      const double y = luminance(p[0], p[1], p[2]);
      minY = std::min(minY, y);
      maxY = std::max(maxY, y);
      if (y > 0) minNZ = std::min(minNZ, y);
      row += y;
    }
    energy += row * w;
  }
  s.min_luminance = img.texels() ? minY : 0;
  s.max_luminance = maxY;
  s.energy = energy;
  s.mean_luminance = energy / (4.0 * kPi);
  s.max_over_mean = s.mean_luminance > 0 ? maxY / s.mean_luminance : 0;
  s.min_nonzero_luminance = std::isfinite(minNZ) ? minNZ : 0;
  s.dynamic_range_log10 = (maxY > 0 && std::isfinite(minNZ)) ? std::log10(maxY / minNZ) : 0;
  return s;
}

}  // namespace envbake
