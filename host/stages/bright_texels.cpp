#include "stages/bright_texels.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/mean_luminance.h"

namespace envbake {

namespace {

// The split over any set of texels: luminance y, solid angle omega(k), direction dir(k), radiance rgb(k), and the
// texel's half extents axes(k, du, dv).
template <class Omega, class Dir, class Rgb, class Axes>
BrightSplit split(size_t n, Omega omega, Dir dir, Rgb rgb, Axes axes, double thresholdOverMean, size_t maxTexels) {
  BrightSplit s;
  s.keep.assign(n, 1.0f);
  std::vector<double> y(n);
  for (size_t t = 0; t < n; ++t) {
    const float* p = rgb(t);
    y[t] = luminance(p[0], p[1], p[2]);
  }
  const SolidAngleSums sums = solidAngleSums(n, [&](size_t t) { return y[t]; }, omega);
  const double energy = sums.energy, area = sums.area, mean = sums.mean();
  auto finish = [&] {
    double rem = 0, rem2 = 0, remMax = 0;
    for (size_t k = 0; k < n; ++k) {
      const double v = y[k] * s.keep[k], w = omega(k);
      rem += v * w;
      rem2 += v * v * w;
      remMax = std::max(remMax, v);
    }
    const double m = rem / area;
    s.remainder_max_over_mean = mean > 0 ? remMax / mean : 0;
    s.remainder_cv = m > 0 ? std::sqrt(std::max(0.0, rem2 / area - m * m)) / m : 0;
  };
  if (thresholdOverMean <= 0 || mean <= 0) {
    finish();
    return s;
  }
  double t = thresholdOverMean * mean;
  std::vector<size_t> above;
  for (size_t k = 0; k < n; ++k)
    if (y[k] > t) above.push_back(k);
  if (above.size() > maxTexels) {
    std::nth_element(above.begin(), above.begin() + maxTexels, above.end(),
                     [&](size_t a, size_t b) { return y[a] > y[b]; });
    t = y[above[maxTexels]];
    std::vector<size_t> kept;
    for (size_t k : above)
      if (y[k] > t) kept.push_back(k);
    above.swap(kept);
  }
  std::sort(above.begin(), above.end());
  s.threshold = t;
  double moved = 0;
  for (size_t k : above) {
    const double keep = t / y[k], w = omega(k);
    const Vec3 d = dir(k);
    BrightTexel b{};
    b.dir = glm::vec3(d);
    Vec3 du, dv;
    axes(k, du, dv);
    b.du = glm::vec3(du), b.dv = glm::vec3(dv);
    const float* p = rgb(k);
    for (int c = 0; c < 3; ++c) b.energy[c] = float(p[c] * (1.0 - keep) * w);
    s.texels.push_back(b);
    s.keep[k] = float(keep);
    moved += (y[k] - t) * w;
  }
  s.energy_fraction = moved / energy;
  finish();
  return s;
}

}  // namespace

BrightSplit splitBrightTexels(const EquirectImage& img, double thresholdOverMean, size_t maxTexels) {
  std::vector<double> rowOmega(img.height);
  for (int j = 0; j < img.height; ++j) rowOmega[j] = equirectRowSolidAngle(j, img.width, img.height);
  const int w = img.width, h = img.height;
  return split(
      img.texels(), [&](size_t k) { return rowOmega[k / w]; },
      [&](size_t k) {
        return rotateY(equirectDirection((int(k % w) + 0.5) / w, (int(k / w) + 0.5) / h), img.yaw_deg);
      },
      [&](size_t k) { return &img.rgb[3 * k]; },
      [&](size_t k, Vec3& du, Vec3& dv) {
        const double u = (int(k % w) + 0.5) / w, v = (int(k / w) + 0.5) / h;
        auto at = [&](double uu, double vv) { return rotateY(equirectDirection(uu, vv), img.yaw_deg); };
        du = 0.5 * (at(u + 0.5 / w, v) - at(u - 0.5 / w, v));
        dv = 0.5 * (at(u, v + 0.5 / h) - at(u, v - 0.5 / h));
      },
      thresholdOverMean, maxTexels);
}

BrightSplit splitBrightTexels(const CubeMap& cube, double thresholdOverMean, size_t maxTexels) {
  const int n = cube.size;
  const std::vector<double> omega = faceTexelSolidAngles(n);
  return split(
      size_t(6) * n * n, [&](size_t k) { return omega[k % (size_t(n) * n)]; },
      [&](size_t k) {
        const int f = int(k / (size_t(n) * n)), j = int(k / n % n), i = int(k % n);
        return glm::normalize(cubeDirection(f, texelCoord(i, n), texelCoord(j, n)));
      },
      [&](size_t k) { return &cube.rgb[3 * k]; },
      [&](size_t k, Vec3& du, Vec3& dv) {
        const int f = int(k / (size_t(n) * n)), j = int(k / n % n), i = int(k % n);
        const double a = texelCoord(i, n), b = texelCoord(j, n), e = 1.0 / n;
        auto at = [&](double aa, double bb) { return glm::normalize(cubeDirection(f, aa, bb)); };
        du = 0.5 * (at(a + e, b) - at(a - e, b));
        dv = 0.5 * (at(a, b + e) - at(a, b - e));
      },
      thresholdOverMean, maxTexels);
}

}  // namespace envbake
