#include "stages/cube_resample.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/conventions.h"
#include "stages/cube_pyramid.h"

namespace envbake {

namespace {

// One interval of the merged edges along a face axis: [lo, hi] in face coordinates, inside input texel `in` and
// output texel `out`.
struct Span {
  double lo, hi;
  int in, out;
};

// The edges k / m (input) and l / n (output) of [0, 1], merged exactly: the spans between consecutive distinct
// edges, each with the input and output texel it lies in. Edge positions are compared as k n against l m.
std::vector<Span> mergedSpans(int m, int n) {
  std::vector<Span> spans;
  int k = 0, l = 0;  // the next input and output edges not yet passed
  long long lo = 0;  // the current span's start, in units of 1 / (m n)
  const double scale = 2.0 / (double(m) * n);
  while (k < m || l < n) {
    const long long nextIn = (long long)(k + 1) * n, nextOut = (long long)(l + 1) * m;
    const long long hi = std::min(nextIn, nextOut);
    spans.push_back({lo * scale - 1.0, hi * scale - 1.0, k, l});
    if (nextIn == hi) ++k;
    if (nextOut == hi) ++l;
    lo = hi;
  }
  return spans;
}

CubeMap resampleByCells(const CubeMap& src, int n) {
  const std::vector<Span> spans = mergedSpans(src.size, n);
  CubeMap out(n);
  std::vector<double> sum(size_t(n) * n * 3), weight(size_t(n) * n);
  for (int f = 0; f < 6; ++f) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(weight.begin(), weight.end(), 0.0);
    for (const Span& y : spans)
      for (const Span& x : spans) {
        const double omega = faceRectSolidAngle(x.lo, y.lo, x.hi, y.hi);
        const float* v = src.at(f, x.in, y.in);
        const size_t t = size_t(y.out) * n + x.out;
        for (int c = 0; c < 3; ++c) sum[3 * t + c] += omega * v[c];
        weight[t] += omega;
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const size_t t = size_t(j) * n + i;
        for (int c = 0; c < 3; ++c) out.at(f, i, j)[c] = float(sum[3 * t + c] / weight[t]);
      }
  }
  return out;
}

}  // namespace

bool cubeTexelsNest(int from, int to) {
  if (to < 1 || from < to || from % to) return false;
  const int ratio = from / to;
  return (ratio & (ratio - 1)) == 0;
}

CubeMap resampleCube(const CubeMap& src, int n) {
  if (n < 1 || src.size < 1)
    throw std::runtime_error("resampleCube: face sizes must be positive, got " + std::to_string(src.size) + " -> " +
                             std::to_string(n));
  if (cubeTexelsNest(src.size, n)) return downsampleCube(src, n);
  return resampleByCells(src, n);
}

}  // namespace envbake
