#include "reference/specular.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/parallel_for.h"

namespace envbake::reference {

double ggxLobe(double c, double alpha) {
  if (c <= 0) return 0;
  const double a2 = alpha * alpha;
  const double t = 0.5 * (1.0 + c) * (a2 - 1.0) + 1.0;
  return a2 / (kPi * t * t) * c;
}

SourceTexels sourceTexels(const EquirectImage& img) {
  SourceTexels s;
  s.width = img.width;
  s.height = img.height;
  s.yaw_deg = img.yaw_deg;
  s.dir.reserve(img.texels());
  s.omega.reserve(img.texels());
  s.rgb.reserve(img.texels());
  for (int j = 0; j < img.height; ++j) {
    const double omega = equirectRowSolidAngle(j, img.width, img.height);
    for (int i = 0; i < img.width; ++i) {
      const Vec3 d = equirectDirection((i + 0.5) / img.width, (j + 0.5) / img.height);
      s.dir.push_back(rotateY(d, img.yaw_deg));
      s.omega.push_back(omega);
      const float* p = img.at(i, j);
      s.rgb.push_back({p[0], p[1], p[2]});
    }
  }
  return s;
}

SourceTexels sourceTexels(const CubeMap& cube) {
  SourceTexels s;
  const int n = cube.size;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        s.dir.push_back(glm::normalize(cubeDirection(f, texelCoord(i, n), texelCoord(j, n))));
        s.omega.push_back(cubeTexelSolidAngle(i, j, n));
        const float* p = cube.at(f, i, j);
        s.rgb.push_back({p[0], p[1], p[2]});
      }
  return s;
}

std::array<double, 3> prefilteredRadiance(const SourceTexels& src, Vec3 r, double alpha) {
  if (alpha == 0) {
    const UV uv = directionToEquirect(rotateY(r, -src.yaw_deg));
    const int i = std::min(int(uv.u * src.width), src.width - 1), j = std::min(int(uv.v * src.height), src.height - 1);
    return src.rgb[size_t(j) * src.width + i];
  }
  double num[3] = {0, 0, 0}, den = 0;
  for (size_t t = 0; t < src.dir.size(); ++t) {
    const double w = ggxLobe(glm::dot(r, src.dir[t]), alpha) * src.omega[t];
    if (w == 0) continue;
    for (int c = 0; c < 3; ++c) num[c] += w * src.rgb[t][c];
    den += w;
  }
  if (den == 0) return {0, 0, 0};
  return {num[0] / den, num[1] / den, num[2] / den};
}

std::vector<std::array<double, 3>> prefilteredTexels(const SourceTexels& src, int n, double alpha,
                                                     const std::vector<TexelId>& texels) {
  std::vector<std::array<double, 3>> out(texels.size());
  parallelFor(texels.size(), [&](size_t k) {
    const TexelId& x = texels[k];
    const Vec3 d = glm::normalize(cubeDirection(x.face, texelCoord(x.i, n), texelCoord(x.j, n)));
    out[k] = prefilteredRadiance(src, d, alpha);
  });
  return out;
}

namespace {
uint64_t mix(uint64_t x) {  // splitmix64
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
double jitter(uint64_t a, uint64_t b, uint64_t c) { return double(mix(mix(mix(a) ^ b) ^ c) >> 11) / 9007199254740992.0; }
}  // namespace

std::vector<TexelId> texelSubset(int n, size_t subset, int allBelow) {
  std::vector<TexelId> t;
  if (n <= allBelow || n <= 4) {
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) t.push_back({f, i, j});
    return t;
  }
  const int perFace = std::max(int(subset / 6), 8);
  const int g = std::max(1, std::min(n - 2, int(std::sqrt(0.8 * perFace))));
  const int e = std::max(1, std::min(n - 2, (perFace - 4 - g * g) / 4));
  for (int f = 0; f < 6; ++f) {
    t.push_back({f, 0, 0});
    t.push_back({f, n - 1, 0});
    t.push_back({f, 0, n - 1});
    t.push_back({f, n - 1, n - 1});
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k < e; ++k) {
        const int s = 1 + std::min(n - 3, int((k + jitter(n, f * 8 + side, k)) / e * (n - 2)));
        switch (side) {
          case 0: t.push_back({f, s, 0}); break;
          case 1: t.push_back({f, s, n - 1}); break;
          case 2: t.push_back({f, 0, s}); break;
          default: t.push_back({f, n - 1, s}); break;
        }
      }
    for (int gy = 0; gy < g; ++gy)
      for (int gx = 0; gx < g; ++gx) {
        const int i = 1 + std::min(n - 3, int((gx + jitter(n, f * 64 + 32, gy * g + gx)) / g * (n - 2)));
        const int j = 1 + std::min(n - 3, int((gy + jitter(n, f * 64 + 33, gy * g + gx)) / g * (n - 2)));
        t.push_back({f, i, j});
      }
  }
  return t;
}

TexelErrors compareTexels(const CubeMap& baked, const std::vector<TexelId>& texels,
                          const std::vector<std::array<double, 3>>& truth) {
  std::vector<double> yb(texels.size()), yt(texels.size());
  for (size_t t = 0; t < texels.size(); ++t) {
    const float* v = baked.at(texels[t].face, texels[t].i, texels[t].j);
    yb[t] = luminance(v[0], v[1], v[2]);
    yt[t] = luminance(truth[t][0], truth[t][1], truth[t][2]);
  }
  return luminanceError(yb, yt);
}

std::vector<double> prefilteredLevel(const SourceTexels& src, int n, double alpha) {
  std::vector<TexelId> all;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) all.push_back({f, i, j});
  const auto v = prefilteredTexels(src, n, alpha, all);
  std::vector<double> rgb;
  rgb.reserve(v.size() * 3);
  for (const auto& c : v) rgb.insert(rgb.end(), c.begin(), c.end());
  return rgb;
}

}  // namespace envbake::reference
