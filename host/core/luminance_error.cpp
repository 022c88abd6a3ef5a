#include "core/luminance_error.h"

#include <algorithm>
#include <cmath>

namespace envbake {

LuminanceError luminanceError(const std::vector<double>& y, const std::vector<double>& truth, double relFloor) {
  return luminanceError(y, truth, std::vector<double>(truth.size(), 1.0), relFloor);
}

LuminanceError luminanceError(const std::vector<double>& y, const std::vector<double>& truth,
                              const std::vector<double>& weight, double relFloor) {
  LuminanceError e;
  const size_t n = truth.size();
  double mean = 0, se = 0, w = 0;
  for (size_t t = 0; t < n; ++t) {
    e.nonfinite += !std::isfinite(y[t]);
    mean += weight[t] * truth[t], w += weight[t];
  }
  w = std::max(w, 1e-300);
  mean /= w;
  e.mean_truth = mean;
  for (size_t t = 0; t < n; ++t) {
    const double diff = std::isfinite(y[t]) ? std::fabs(y[t] - truth[t]) : INFINITY;
    se += weight[t] * diff * diff;
    e.max_abs_error = std::max(e.max_abs_error, diff);
    const double d = std::max(truth[t], relFloor * mean);
    if (d > 0 && diff / d > e.max_rel_error) e.max_rel_error = diff / d, e.worst = t;
  }
  e.rel_rmse = mean > 0 ? std::sqrt(se / w) / mean : 0;
  if (e.nonfinite) e.rel_rmse = e.max_rel_error = INFINITY;
  return e;
}

}  // namespace envbake
