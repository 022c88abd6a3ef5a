#include "core/luminance_error.h"

#include <algorithm>
#include <cmath>

namespace envbake {

LuminanceError luminanceError(const std::vector<double>& y, const std::vector<double>& truth, double relFloor) {
  LuminanceError e;
  const size_t n = truth.size();
  double mean = 0, se = 0;
  for (size_t t = 0; t < n; ++t) {
    e.nonfinite += !std::isfinite(y[t]);
    mean += truth[t];
  }
  mean /= std::max<size_t>(n, 1);
  e.mean_truth = mean;
  for (size_t t = 0; t < n; ++t) {
    const double diff = std::isfinite(y[t]) ? std::fabs(y[t] - truth[t]) : INFINITY;
    se += diff * diff;
    e.max_abs_error = std::max(e.max_abs_error, diff);
    const double d = std::max(truth[t], relFloor * mean);
    if (d > 0 && diff / d > e.max_rel_error) e.max_rel_error = diff / d, e.worst = t;
  }
  e.rel_rmse = mean > 0 ? std::sqrt(se / n) / mean : 0;
  if (e.nonfinite) e.rel_rmse = e.max_rel_error = INFINITY;
  return e;
}

}  // namespace envbake
