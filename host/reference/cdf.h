// CPU reference of the importance-sampling tables (kernels/cdf.cl, host/stages/cdf.cpp): the same definitions in double
// precision, summed plainly, for the tests to compare against. Also each texel's probability, for the sampling
// statistics.
#pragma once
#include <vector>

#include "core/equirect_image.h"

namespace envbake::reference {

struct CdfReference {
  int width = 0, height = 0;
  std::vector<double> conditional, marginal, row_integrals, probability;  // probability: per texel, sums to 1
  double integral = 0;
};

CdfReference cdfTables(const EquirectImage& grid, bool compensated);

}  // namespace envbake::reference
