#include "core/ggx_sampling.h"

#include <cmath>
#include <glm/vec2.hpp>

namespace envbake {

double radicalInverse2(uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
  i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
  i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
  i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
  return double(i) * 0x1p-32;
}

double ggxD(double cosThetaH, double alpha) {
  const double a2 = alpha * alpha, t = cosThetaH * cosThetaH * (a2 - 1.0) + 1.0;
  return a2 / (kPi * t * t);
}

std::vector<LobeSample> ggxLobeSamples(int count, double alpha) {
  std::vector<LobeSample> out;
  const double a2 = alpha * alpha;
  for (int i = 0; i < count; ++i) {
    const double u1 = (i + 0.5) / count, u2 = radicalInverse2(uint32_t(i));
    const double cos2 = (1.0 - u1) / (1.0 + (a2 - 1.0) * u1);
    const double nl = 2.0 * cos2 - 1.0;
    if (nl <= 0) continue;
    const double ch = std::sqrt(cos2), sh = std::sqrt(std::max(0.0, 1.0 - cos2)), phi = 2.0 * kPi * u2;
    const Vec3 h{sh * std::cos(phi), sh * std::sin(phi), ch};
    const Vec3 l(2.0 * ch * glm::dvec2(h), nl);  // 2 (n.h) h - n, with l.z = n.l from cos2 directly
    out.push_back({glm::normalize(l), ggxD(ch, alpha) / 4.0});
  }
  return out;
}

double ggxLobeIntegral(double alpha) {
  // 2 pi * integral over c = n.l in (0, 1] of D(sqrt((1 + c) / 2)) c dc, in x = 1 - c on a log scale: the lobe
  // is alpha^2 wide in x, so a uniform grid in ln x resolves it at any alpha.
  const int steps = 20000;
  const double lo = std::log(1e-16), hi = 0.0, dt = (hi - lo) / steps;
  double sum = 0;
  for (int k = 0; k < steps; ++k) {
    const double x = std::exp(lo + (k + 0.5) * dt), c = 1.0 - x;
    sum += ggxD(std::sqrt(0.5 * (1.0 + c)), alpha) * c * x * dt;
  }
  return 2.0 * kPi * sum;
}

}  // namespace envbake
