#include "stages/cube_pyramid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/conventions.h"

namespace envbake {

CubePyramid buildCubePyramid(const CubeMap& base) {
  CubePyramid p;
  for (int n = base.size;; n /= 2) {
    p.sizes.push_back(n);
    if (n == 1) break;
  }
  size_t total = 0;
  for (int n : p.sizes) {
    p.offsets.push_back(total);
    total += size_t(6) * (n + 2) * (n + 2);
  }
  p.rgba.assign(total * 4, 0.0f);
  auto interior = [&](int lv, int face, int i, int j) {
    const int s = p.sizes[lv] + 2;
    return &p.rgba[(p.offsets[lv] + (size_t(face) * s + j + 1) * s + i + 1) * 4];
  };
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < base.size; ++j)
      for (int i = 0; i < base.size; ++i) std::copy_n(base.at(f, i, j), 3, interior(0, f, i, j));
  CubeMap level = base;
  for (int lv = 1; lv < p.levels(); ++lv) {
    level = downsampleCube(level, p.sizes[lv]);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < level.size; ++j)
        for (int i = 0; i < level.size; ++i) std::copy_n(level.at(f, i, j), 3, interior(lv, f, i, j));
  }
  // Borders: the neighbouring face's texel under the border texel's direction.
  for (int lv = 0; lv < p.levels(); ++lv) {
    const int n = p.sizes[lv], s = n + 2;
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < s; ++y)
        for (int x = 0; x < s; ++x) {
          if (x > 0 && x <= n && y > 0 && y <= n) continue;
          const double a = 2.0 * (x - 0.5) / n - 1.0, b = 2.0 * (y - 0.5) / n - 1.0;
          const FaceCoord fc = directionToFace(cubeDirection(f, a, b));
          const int i = std::clamp(int(std::floor((fc.a + 1.0) * 0.5 * n)), 0, n - 1);
          const int j = std::clamp(int(std::floor((fc.b + 1.0) * 0.5 * n)), 0, n - 1);
          std::copy_n(interior(lv, fc.face, i, j), 4, &p.rgba[(p.offsets[lv] + (size_t(f) * s + y) * s + x) * 4]);
        }
  }
  return p;
}

CubeMap downsampleCube(const CubeMap& base, int n) {
  const int ratio = n > 0 ? base.size / n : 0;
  if (n < 1 || base.size % n || ratio < 1 || (ratio & (ratio - 1)))
    throw std::runtime_error("downsampleCube: face size " + std::to_string(base.size) + " is not " +
                             std::to_string(n) + " times a power of two");
  CubeMap cur = base;
  while (cur.size > n) {
    const int c = cur.size, h = c / 2;
    if (c % 2) throw std::runtime_error("downsampleCube: face sizes must differ by a power of two");
    const std::vector<double> omega = faceTexelSolidAngles(c);
    CubeMap next(h);
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < h; ++i) {
          double sum[3] = {0, 0, 0}, w = 0;
          for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di) {
              const double o = omega[size_t(2 * j + dj) * c + 2 * i + di];
              const float* v = cur.at(f, 2 * i + di, 2 * j + dj);
              for (int ch = 0; ch < 3; ++ch) sum[ch] += o * v[ch];
              w += o;
            }
          for (int ch = 0; ch < 3; ++ch) next.at(f, i, j)[ch] = float(sum[ch] / w);
        }
    cur = std::move(next);
  }
  return cur;
}

}  // namespace envbake
