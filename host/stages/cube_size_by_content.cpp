#include "stages/cube_size_by_content.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/cube_sampling.h"
#include "core/parallel_for.h"
#include "core/stopwatch.h"
#include "stages/cube_pyramid.h"

namespace envbake {

namespace {

std::vector<double> lumaOf(const CubeMap& c) {
  std::vector<double> y(c.rgb.size() / 3);
  for (size_t t = 0; t < y.size(); ++t) y[t] = luminance(c.rgb[3 * t], c.rgb[3 * t + 1], c.rgb[3 * t + 2]);
  return y;
}

// Where fine texel i falls in a coarse face: the coarse texel left of it and the weight of the next, or i0 = -1 when
// a tap lies beyond the face (the seamless read, sampleCube, takes those).
struct Tap {
  int i0;
  double w1;
};

std::vector<Tap> tapsOf(int coarse, int fine) {
  std::vector<Tap> taps(static_cast<size_t>(fine));
  for (int i = 0; i < fine; ++i) {
    const double s = (i + 0.5) * coarse / fine - 0.5;
    const int i0 = int(std::floor(s));
    taps[size_t(i)] = i0 >= 0 && i0 + 1 < coarse ? Tap{i0, s - i0} : Tap{-1, 0.0};
  }
  return taps;
}

double seamlessLuminance(const CubeMap& coarse, int face, int i, int j, int m) {
  const Rgb3 c = sampleCube(coarse, cubeDirection(face, texelCoord(i, m), texelCoord(j, m)));
  return luminance(c.r, c.g, c.b);
}

}  // namespace

double magnificationError(const CubeMap& coarse, const CubeMap& fine) {
  const int n = coarse.size, m = fine.size;
  const std::vector<double> yc = lumaOf(coarse), yf = lumaOf(fine);
  const std::vector<Tap> taps = tapsOf(n, m);
  std::vector<double> sq(size_t(6) * m, 0.0), truth(size_t(6) * m, 0.0);
  parallelFor(size_t(6) * m, [&](size_t row) {
    const int f = int(row / m), j = int(row % m);
    const Tap& tj = taps[size_t(j)];
    for (int i = 0; i < m; ++i) {
      const Tap& ti = taps[size_t(i)];
      double y;
      if (ti.i0 < 0 || tj.i0 < 0) {
        y = seamlessLuminance(coarse, f, i, j, m);
      } else {
        const double* r0 = &yc[(size_t(f) * n + tj.i0) * n + ti.i0];
        const double* r1 = r0 + n;
        const double a = r0[0] + ti.w1 * (r0[1] - r0[0]), b = r1[0] + ti.w1 * (r1[1] - r1[0]);
        y = a + tj.w1 * (b - a);
      }
      const double t = yf[(size_t(f) * m + j) * m + i];
      sq[row] += (y - t) * (y - t);
      truth[row] += t;
    }
  });
  double s = 0, tsum = 0;
  for (size_t r = 0; r < sq.size(); ++r) s += sq[r], tsum += truth[r];
  const double count = 6.0 * m * m;
  return tsum > 0 ? std::sqrt(s / count) / (tsum / count) : 0.0;
}

CubeSizeChoice chooseCubeSizeByContent(const CubeMap& level0AtCap, int minSize, double limit) {
  const Stopwatch sw;
  CubeSizeChoice c;
  c.cap = c.face_size = level0AtCap.size;
  c.min_size = std::max(minSize, 1);
  c.limit = limit;
  CubeMap cur = level0AtCap;
  while (cur.size / 2 >= c.min_size) {
    cur = downsampleCube(cur, cur.size / 2);
    const double e = magnificationError(cur, level0AtCap);
    c.trials.push_back({cur.size, e});
    if (!(e <= limit)) break;
    c.face_size = cur.size;
  }
  c.ms = sw.ms();
  return c;
}


}  // namespace envbake
