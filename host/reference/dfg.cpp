#include "reference/dfg.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/conventions.h"

namespace envbake::reference {

std::array<double, 2> dfgTexel(double NoV, double roughness, bool multiscatter, int uCells, int phiCells) {
  const double alpha = roughness * roughness, a2 = alpha * alpha;
  const double vx = std::sqrt(std::max(0.0, 1.0 - NoV * NoV)), vz = NoV;
  std::vector<double> cosPhi(phiCells);
  for (int p = 0; p < phiCells; ++p) cosPhi[p] = std::cos(kPi * (p + 0.5) / phiCells);

  double scale = 0, bias = 0;
  for (int k = 0; k <= uCells; ++k) {
    // The cell's edges as 1 - u; the last cell reaches u = 1.
    const double top = std::exp(-20.0 * k / uCells), bottom = k == uCells ? 0.0 : std::exp(-20.0 * (k + 1) / uCells);
    const double width = top - bottom;
    const double oneMinusU = 0.5 * (top + bottom), u = 1.0 - oneMinusU;
    const double cos2 = oneMinusU / (oneMinusU + a2 * u);
    const double NoH = std::sqrt(cos2), sinH = std::sqrt(a2 * u / (oneMinusU + a2 * u));
    double rowScale = 0, rowBias = 0;
    for (int p = 0; p < phiCells; ++p) {
      // h = (sinH cos phi, sinH sin phi, NoH); l = 2 (v.h) h - v.
      const double VoH = vx * sinH * cosPhi[p] + vz * NoH;
      const double NoL = 2.0 * VoH * NoH - vz;
      if (NoL <= 0) continue;
      const double vis =
          0.5 / (NoL * std::sqrt(NoV * NoV * (1 - a2) + a2) + NoV * std::sqrt(NoL * NoL * (1 - a2) + a2));
      const double weight = 4.0 * vis * NoL * VoH / NoH;
      const double q = 1.0 - VoH, fc = q * q * q * q * q;  // (1 - v.h)^5
      rowScale += (1.0 - fc) * weight;
      rowBias += fc * weight;
    }
    scale += width * rowScale / phiCells;
    bias += width * rowBias / phiCells;
  }
  if (multiscatter) return {bias, scale + bias};
  return {scale, bias};
}

}  // namespace envbake::reference
