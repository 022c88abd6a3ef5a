#include "stages/chain_tail_by_content.h"

#include <cmath>

#include "core/conventions.h"
#include "core/cube_sampling.h"
#include "core/stopwatch.h"

namespace envbake {

double readBackError(const CubeMap& stored, const CubeMap& wanted) {
  const int n = wanted.size;
  double se = 0, sum = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Rgb3 c = sampleCube(stored, cubeDirection(f, texelCoord(i, n), texelCoord(j, n)));
        const Rgb3 w = cubeTexel(wanted, f, i, j);
        const double y = luminance(c.r, c.g, c.b), t = luminance(w.r, w.g, w.b);
        se += (y - t) * (y - t), sum += t;
      }
  const double texels = 6.0 * n * n, mean = sum / texels;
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
