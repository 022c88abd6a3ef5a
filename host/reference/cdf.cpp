#include "reference/cdf.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"

namespace envbake::reference {

CdfReference cdfTables(const EquirectImage& g, bool compensated) {
  CdfReference r;
  const int W = g.width, H = g.height;
  r.width = W;
  r.height = H;
  std::vector<double> y(size_t(W) * H);
  double e = 0, a = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const float* p = g.at(i, j);
      y[size_t(j) * W + i] = std::max(0.0, luminance(p[0], p[1], p[2]));
      e += y[size_t(j) * W + i] * equirectRowSolidAngle(j, W, H);
      a += equirectRowSolidAngle(j, W, H);
    }
  if (compensated)
    for (double& v : y) v = std::max(0.0, v - e / a);
  std::vector<double> w(y.size());
  double total = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) total += w[size_t(j) * W + i] = y[size_t(j) * W + i] * std::sin(kPi * (j + 0.5) / H);
  if (!(total > 0))
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) total += w[size_t(j) * W + i] = std::sin(kPi * (j + 0.5) / H);
  r.conditional.assign(size_t(H) * (W + 1), 0.0);
  r.row_integrals.assign(H, 0.0);
  r.marginal.assign(H + 1, 0.0);
  for (int j = 0; j < H; ++j) {
    double* c = &r.conditional[size_t(j) * (W + 1)];
    for (int i = 0; i < W; ++i) c[i + 1] = c[i] + w[size_t(j) * W + i];
    const double sum = c[W];
    for (int i = 1; i <= W; ++i) c[i] = sum > 0 ? c[i] / sum : double(i) / W;
    r.row_integrals[j] = sum / W;
    r.marginal[j + 1] = r.marginal[j] + r.row_integrals[j] / H;
  }
  r.integral = r.marginal[H];
  for (double& m : r.marginal) m /= r.integral;
  r.probability.resize(w.size());
  for (size_t k = 0; k < w.size(); ++k) r.probability[k] = w[k] / total;
  return r;
}

}  // namespace envbake::reference
