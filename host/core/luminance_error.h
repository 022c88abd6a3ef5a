// The luminance error of baked texels against their true values (docs/conventions.md "Error"). Over the texels t,
// with Y_t the baked luminance and T_t the true one:
//
//   relRMSE = sqrt(mean_t (Y_t - T_t)^2) / mean_t T_t                     (0 when mean T is 0)
//   worst   = max_t |Y_t - T_t| / max(T_t, relFloor * mean_t T_t)         (texels where that is 0 left out)
//
// Weighted, each texel t stands for w_t texels of the level it was drawn from (host/reference/level_sample.h), and
// every mean is the w-weighted mean: an estimate of the whole level's relRMSE from a stratified sample of it.
// relFloor is 1% in docs/conventions.md, so that near-black texels do not dominate. A non-finite Y_t is an
// infinite error: it makes both measures infinite. Summed in texel order in double precision, so the result does
// not depend on who calls it (the manifest's, envbake verify's, envbake chart's and the tests' errors agree).
#pragma once
#include <cstddef>
#include <vector>

namespace envbake {

struct LuminanceError {
  double rel_rmse = 0, max_rel_error = 0;
  size_t worst = 0;          // index of the worst texel (by max_rel_error)
  double mean_truth = 0;     // mean T_t
  double max_abs_error = 0;  // max |Y_t - T_t|, for black maps, where relative errors say nothing
  size_t nonfinite = 0;      // texels whose Y_t is NaN or Inf
};

// y and truth: one luminance per texel, the same texels in the same order.
LuminanceError luminanceError(const std::vector<double>& y, const std::vector<double>& truth,
                              double relFloor = 0.01);
// The same with a weight per texel (> 0), in the same order.
LuminanceError luminanceError(const std::vector<double>& y, const std::vector<double>& truth,
                              const std::vector<double>& weight, double relFloor = 0.01);

}  // namespace envbake
