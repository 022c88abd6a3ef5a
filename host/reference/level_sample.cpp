#include "reference/level_sample.h"

#include <algorithm>
#include <array>
#include <numeric>

namespace envbake::reference {

namespace {

enum class Stratum { Corner, Edge, Interior };

double texelLuminance(const CubeMap& c, const TexelId& t) {
  const float* v = c.at(t.face, t.i, t.j);
  return luminance(v[0], v[1], v[2]);
}

Stratum positionStratum(const TexelId& t, int n) {
  const bool u = t.i == 0 || t.i == n - 1, v = t.j == 0 || t.j == n - 1;
  return u && v ? Stratum::Corner : (u || v ? Stratum::Edge : Stratum::Interior);
}

std::vector<TexelId> everyTexel(int n) {
  std::vector<TexelId> all;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) all.push_back({f, i, j});
  return all;
}

}  // namespace

std::vector<int> brightTexels(const CubeMap& level, size_t most) {
  const int n = level.size;
  const std::vector<TexelId> all = everyTexel(n);
  std::vector<double> y(all.size());
  for (size_t k = 0; k < all.size(); ++k) y[k] = texelLuminance(level, all[k]);
  const double mean = std::accumulate(y.begin(), y.end(), 0.0) / double(y.size());
  std::vector<int> order;
  for (size_t k = 0; k < all.size(); ++k)
    if (y[k] > kBrightOverMean * mean) order.push_back(int(k));
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return y[size_t(a)] > y[size_t(b)]; });
  order.resize(std::min(order.size(), most));
  return order;
}

LevelSample levelSample(int n, const std::vector<int>& bright, size_t subset, int allBelow) {
  const std::vector<TexelId> all = everyTexel(n);
  LevelSample s;
  if (n <= allBelow || n <= 4) {
    s.ids = all, s.weight.assign(all.size(), 1.0);
    return s;
  }
  std::vector<char> isBright(all.size(), 0);
  for (size_t k = 0; k < std::min(bright.size(), subset / 2); ++k)
    if (bright[k] >= 0 && size_t(bright[k]) < all.size() && !isBright[size_t(bright[k])])
      isBright[size_t(bright[k])] = 1, s.ids.push_back(all[size_t(bright[k])]);
  s.weight.assign(s.ids.size(), 1.0);
  const auto index = [n](const TexelId& t) { return (size_t(t.face) * n + t.j) * n + t.i; };
  std::array<double, 3> inLevel{}, compared{};
  for (size_t k = 0; k < all.size(); ++k)
    if (!isBright[k]) inLevel[size_t(positionStratum(all[k], n))] += 1;
  std::vector<TexelId> rest;
  for (const TexelId& t : texelSubset(n, subset, allBelow))
    if (!isBright[index(t)]) rest.push_back(t), compared[size_t(positionStratum(t, n))] += 1;
  for (const TexelId& t : rest) {
    const size_t st = size_t(positionStratum(t, n));
    s.ids.push_back(t), s.weight.push_back(inLevel[st] / compared[st]);
  }
  return s;
}

LevelSample levelSample(const CubeMap& level, size_t subset, int allBelow) {
  return levelSample(level.size, brightTexels(level, subset / 2), subset, allBelow);
}

TexelErrors compareTexels(const CubeMap& baked, const LevelSample& sample,
                          const std::vector<std::array<double, 3>>& truth) {
  std::vector<double> yb(sample.ids.size()), yt(sample.ids.size());
  for (size_t t = 0; t < sample.ids.size(); ++t) {
    yb[t] = texelLuminance(baked, sample.ids[t]);
    yt[t] = luminance(truth[t][0], truth[t][1], truth[t][2]);
  }
  return luminanceError(yb, yt, sample.weight);
}

}  // namespace envbake::reference
