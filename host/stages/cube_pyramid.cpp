#include "stages/cube_pyramid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/conventions.h"
#include "core/parallel_for.h"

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
  // Faces and levels on every hardware thread (the device waits for the pyramid); each item writes its own texels.
  auto copyLevel = [&](const CubeMap& level, int lv) {
    parallelFor(6, [&](size_t f) {
      for (int j = 0; j < level.size; ++j)
        for (int i = 0; i < level.size; ++i) std::copy_n(level.at(int(f), i, j), 3, interior(lv, int(f), i, j));
    });
  };
  copyLevel(base, 0);
  CubeMap level = base;
  for (int lv = 1; lv < p.levels(); ++lv) {
    level = downsampleCube(level, p.sizes[lv]);
    copyLevel(level, lv);
  }
  // Borders: the neighbouring face's texel under the border texel's direction.
  parallelFor(size_t(p.levels()) * 6, [&](size_t item) {
    const int lv = int(item / 6), f = int(item % 6);
    const int n = p.sizes[lv], s = n + 2;
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; x += (y == 0 || y == s - 1) ? 1 : s - 1) {  // the border ring only
        const double a = 2.0 * (x - 0.5) / n - 1.0, b = 2.0 * (y - 0.5) / n - 1.0;
        const FaceCoord fc = directionToFace(cubeDirection(f, a, b));
        const int i = std::clamp(int(std::floor((fc.a + 1.0) * 0.5 * n)), 0, n - 1);
        const int j = std::clamp(int(std::floor((fc.b + 1.0) * 0.5 * n)), 0, n - 1);
        std::copy_n(interior(lv, fc.face, i, j), 4, &p.rgba[(p.offsets[lv] + (size_t(f) * s + y) * s + x) * 4]);
      }
  });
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
    parallelFor(size_t(6) * h, [&](size_t row) {
      const int f = int(row / h), j = int(row % h);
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
    });
    cur = std::move(next);
  }
  return cur;
}

}  // namespace envbake
