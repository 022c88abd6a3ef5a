#include "stages/chain_tail_by_content.h"

#include <cmath>

#include "core/conventions.h"
#include "core/cube_sampling.h"
#include "core/stopwatch.h"

namespace envbake {

double readBackError(const CubeMap& stored, const CubeMap& wanted) {
  const CubeMap read = readAtTexelCentres(stored, wanted.size);
  double se = 0, sum = 0;
  for (size_t t = 0; t < wanted.rgb.size(); t += 3) {
    const double y = luminance(read.rgb[t], read.rgb[t + 1], read.rgb[t + 2]);
    const double w = luminance(wanted.rgb[t], wanted.rgb[t + 1], wanted.rgb[t + 2]);
    se += (y - w) * (y - w), sum += w;
  }
  const double texels = double(wanted.rgb.size() / 3), mean = sum / texels;
  return mean > 0 ? std::sqrt(se / texels) / mean : 0.0;
}

ChainTailChoice chooseChainTail(const std::vector<const CubeMap*>& levels, const std::vector<double>& estimates,
                                double target) {
  const Stopwatch sw;
  ChainTailChoice c;
  c.full_count = c.stored = int(levels.size());
  c.target = target;
  for (int keep = c.full_count - 1; keep >= 1; --keep) {
    bool fits = true;
    for (int k = keep; k < c.full_count && fits; ++k) {
      const double e = readBackError(*levels[size_t(keep - 1)], *levels[size_t(k)]);
      c.trials.push_back({k, keep - 1, e, estimates[size_t(k)]});
      fits = e + estimates[size_t(k)] <= target;
    }
    if (!fits) break;
    c.stored = keep;
  }
  c.ms = sw.ms();
  return c;
}

}  // namespace envbake
