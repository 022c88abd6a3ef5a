#include "core/mean_luminance.h"

#include <algorithm>
#include <vector>

#include "core/conventions.h"

namespace envbake {

SolidAngleSums luminanceSums(const EquirectImage& img, bool clampNegative) {
  const size_t w = size_t(img.width);
  std::vector<double> rowOmega(img.height);
  for (int j = 0; j < img.height; ++j) rowOmega[j] = equirectRowSolidAngle(j, img.width, img.height);
  return solidAngleSums(
      img.texels(),
      [&](size_t t) {
        const double y = luminance(img.rgb[3 * t], img.rgb[3 * t + 1], img.rgb[3 * t + 2]);
        return clampNegative ? std::max(0.0, y) : y;
      },
      [&](size_t t) { return rowOmega[t / w]; });
}

}  // namespace envbake
