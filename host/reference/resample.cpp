#include "reference/resample.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/mean_luminance.h"
#include "core/parallel_for.h"

namespace envbake::reference {

namespace {

// Cube texel (face * n * n + j * n + i) seen in direction (phi, z = cos theta) of the source, after the yaw.
int cubeTexelAt(const EquirectImage& src, int n, double phi, double z) {
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  const FaceCoord fc = directionToFace(rotateY({s * std::cos(phi), z, s * std::sin(phi)}, src.yaw_deg));
  const int i = std::clamp(int(std::floor((fc.a + 1.0) * 0.5 * n)), 0, n - 1);
  const int j = std::clamp(int(std::floor((fc.b + 1.0) * 0.5 * n)), 0, n - 1);
  return (fc.face * n + j) * n + i;
}

// Every source texel starts as gridPhi x gridTheta pieces well below the smallest cube texel (a third of 2/n across,
// at the face corners), so that the corner test never sees a piece that spans a whole cube texel.
struct StartGrid {
  int phi, theta;
};
StartGrid startGrid(const EquirectImage& src, int n) {
  const double smallestCubeTexel = (2.0 / n) / 3.0;
  return {std::max(1, int(std::ceil(2.0 * (2.0 * kPi / src.width) / smallestCubeTexel))),
          std::max(1, int(std::ceil(2.0 * (kPi / src.height) / smallestCubeTexel)))};
}

// Texels brighter than the mean are split log2(Y / mean) levels deeper, at most extraDepth more.
int splitDepth(const float* L, double meanY, int baseDepth, int extraDepth) {
  const double y = luminance(L[0], L[1], L[2]);
  const int extra = (meanY > 0 && y > meanY) ? int(std::ceil(std::log2(y / meanY))) : 0;
  return baseDepth + std::min(extra, extraDepth);
}

struct Splitter {
  const EquirectImage& src;
  int n;
  int maxDepth;  // for the texel being split
  ReferenceCube& out;

  int texelAt(double phi, double z) const { return cubeTexelAt(src, n, phi, z); }

  void credit(int texel, const float* L, double area) {
    for (int ch = 0; ch < 3; ++ch) out.rgb[size_t(texel) * 3 + ch] += L[ch] * area;
    out.area[size_t(texel)] += area;
  }

  // Piece [phi0, phi1] x [z1, z0] (z0 > z1) of a source texel with radiance L.
  void split(double phi0, double phi1, double z0, double z1, const float* L, int depth) {
    const double area = (phi1 - phi0) * (z0 - z1);
    const int c = texelAt(phi0, z0);
    if (c == texelAt(phi1, z0) && c == texelAt(phi0, z1) && c == texelAt(phi1, z1)) return credit(c, L, area);
    if (depth == maxDepth) return credit(texelAt(0.5 * (phi0 + phi1), 0.5 * (z0 + z1)), L, area);
    const double pm = 0.5 * (phi0 + phi1), zm = 0.5 * (z0 + z1);
    split(phi0, pm, z0, zm, L, depth + 1);
    split(pm, phi1, z0, zm, L, depth + 1);
    split(phi0, pm, zm, z1, L, depth + 1);
    split(pm, phi1, zm, z1, L, depth + 1);
  }
};

}  // namespace

ReferenceCube resampleEquirectToCube(const EquirectImage& src, int n, int baseDepth, int extraDepth) {
  ReferenceCube out;
  out.size = n;
  out.rgb.assign(size_t(6) * n * n * 3, 0.0);
  out.area.assign(size_t(6) * n * n, 0.0);
  Splitter sp{src, n, baseDepth, out};
  const int w = src.width, h = src.height;
  const double meanY = meanLuminance(src);
  const auto [gridPhi, gridTheta] = startGrid(src, n);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const float* L = src.at(i, j);
      sp.maxDepth = splitDepth(L, meanY, baseDepth, extraDepth);
      for (int gj = 0; gj < gridTheta; ++gj) {
        // Split the row evenly in theta (pieces of similar shape), integrate exactly in z = cos theta.
        const double t0 = kPi * (j + double(gj) / gridTheta) / h, t1 = kPi * (j + double(gj + 1) / gridTheta) / h;
        const double z0 = std::cos(t0), z1 = std::cos(t1);
        for (int gi = 0; gi < gridPhi; ++gi) {
          const double p0 = 2.0 * kPi * (i + double(gi) / gridPhi) / w - kPi;
          const double p1 = 2.0 * kPi * (i + double(gi + 1) / gridPhi) / w - kPi;
          sp.split(p0, p1, z0, z1, L, 0);
        }
      }
    }
  }
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const size_t t = (size_t(f) * n + j) * n + i;
        const double omega = cubeTexelSolidAngle(i, j, n);
        for (int ch = 0; ch < 3; ++ch) out.rgb[t * 3 + ch] /= omega;
      }
  return out;
}

namespace {

// The splitting of one source texel against one cube texel: the area of the piece [phi0, phi1] x [z1, z0] that lies
// in `target`.
struct TexelClipper {
  const EquirectImage& src;
  int n, target, maxDepth;

  int texelAt(double phi, double z) const { return cubeTexelAt(src, n, phi, z); }
  // c00 .. c11: the cube texels of the corners (phi0, z0), (phi1, z0), (phi0, z1), (phi1, z1).
  double areaIn(double phi0, double phi1, double z0, double z1, int c00, int c10, int c01, int c11, int depth) const {
    const double area = (phi1 - phi0) * (z0 - z1);
    if (c00 == c10 && c00 == c01 && c00 == c11) return c00 == target ? area : 0.0;
    const bool any = c00 == target || c10 == target || c01 == target || c11 == target;
    // No corner inside: the piece can still hold a corner of the target, but only while it is not much smaller
    // than the target; below a 32nd of the start piece that sliver is ignored.
    if (!any && depth >= 5) return 0.0;
    const double pm = 0.5 * (phi0 + phi1), zm = 0.5 * (z0 + z1);
    if (depth >= maxDepth) return texelAt(pm, zm) == target ? area : 0.0;
    const int cm0 = texelAt(pm, z0), c0m = texelAt(phi0, zm), cmm = texelAt(pm, zm), c1m = texelAt(phi1, zm),
              cm1 = texelAt(pm, z1);
    return areaIn(phi0, pm, z0, zm, c00, cm0, c0m, cmm, depth + 1) + areaIn(pm, phi1, z0, zm, cm0, c10, cmm, c1m, depth + 1) +
           areaIn(phi0, pm, zm, z1, c0m, cmm, c01, cm1, depth + 1) + areaIn(pm, phi1, zm, z1, cmm, c1m, cm1, c11, depth + 1);
  }
  double areaIn(double phi0, double phi1, double z0, double z1) const {
    return areaIn(phi0, phi1, z0, z1, texelAt(phi0, z0), texelAt(phi1, z0), texelAt(phi0, z1), texelAt(phi1, z1), 0);
  }
};

// The source texels that cube texel (face, i, j) can overlap: rows [j0, j1] and, in each, the columns of one arc
// [c0, c0 + count) (mod width).
struct SourceWindow {
  int j0, j1, c0, count;
};
SourceWindow sourceWindow(const EquirectImage& src, int n, const TexelId& t) {
  const int w = src.width, h = src.height;
  const int m = std::max(16, int(std::ceil(4.0 * (2.0 / n) / (kPi / h))));  // points per edge: 4 per source row
  std::vector<double> phis;
  double vmin = 1, vmax = 0;
  auto visit = [&](double a, double b) {
    const UV uv = directionToEquirect(rotateY(glm::normalize(cubeDirection(t.face, a, b)), -src.yaw_deg));
    vmin = std::min(vmin, uv.v), vmax = std::max(vmax, uv.v);
    phis.push_back(uv.u);
  };
  const double x0 = 2.0 * t.i / n - 1.0, y0 = 2.0 * t.j / n - 1.0, d = 2.0 / n;
  for (int k = 0; k <= m; ++k) {
    const double f = double(k) / m;
    visit(x0 + f * d, y0), visit(x0 + f * d, y0 + d), visit(x0, y0 + f * d), visit(x0 + d, y0 + f * d);
  }
  // A pole inside the texel: every column of the rows next to it.
  for (double y : {1.0, -1.0}) {
    const FaceCoord fc = directionToFace(Vec3(0, y, 0));
    if (fc.face == t.face && fc.a >= x0 && fc.a <= x0 + d && fc.b >= y0 && fc.b <= y0 + d)
      (y > 0 ? vmin : vmax) = y > 0 ? 0.0 : 1.0, phis.clear();
  }
  SourceWindow win;
  win.j0 = std::max(0, int(std::floor(vmin * h)) - 1);
  win.j1 = std::min(h - 1, int(std::floor(vmax * h)) + 1);
  if (phis.empty()) {
    win.c0 = 0, win.count = w;
    return win;
  }
  // The smallest arc holding every u: the complement of the largest gap between neighbours on the circle.
  std::sort(phis.begin(), phis.end());
  double gap = phis.front() + 1.0 - phis.back(), start = phis.front();
  for (size_t k = 1; k < phis.size(); ++k)
    if (phis[k] - phis[k - 1] > gap) gap = phis[k] - phis[k - 1], start = phis[k];
  const double arc = 1.0 - gap;
  win.c0 = int(std::floor(start * w)) - 1;
  win.count = std::min(w, int(std::ceil(arc * w)) + 3);
  return win;
}

}  // namespace

std::vector<std::array<double, 3>> boxFilteredTexels(const EquirectImage& img, int n,
                                                     const std::vector<TexelId>& texels, int maxDepth,
                                                     int extraDepth) {
  const int w = img.width, h = img.height;
  const double meanY = meanLuminance(img);
  const StartGrid grid = startGrid(img, n);  // named members: clang 14's lambdas cannot capture structured bindings
  const int gridPhi = grid.phi, gridTheta = grid.theta;
  std::vector<std::array<double, 3>> out(texels.size());
  parallelFor(texels.size(), [&](size_t k) {
    const TexelId& t = texels[k];
    const SourceWindow win = sourceWindow(img, n, t);
    TexelClipper clip{img, n, (t.face * n + t.j) * n + t.i, maxDepth};
    double acc[3] = {0, 0, 0}, areaSum = 0;
    for (int j = win.j0; j <= win.j1; ++j)
      for (int c = 0; c < win.count; ++c) {
        const int i = ((win.c0 + c) % w + w) % w;
        const float* L = img.at(i, j);
        clip.maxDepth = splitDepth(L, meanY, maxDepth, extraDepth);
        double area = 0;
        for (int gj = 0; gj < gridTheta; ++gj) {
          const double z0 = std::cos(kPi * (j + double(gj) / gridTheta) / h);
          const double z1 = std::cos(kPi * (j + double(gj + 1) / gridTheta) / h);
          for (int gi = 0; gi < gridPhi; ++gi) {
            const double p0 = 2.0 * kPi * (i + double(gi) / gridPhi) / w - kPi;
            const double p1 = 2.0 * kPi * (i + double(gi + 1) / gridPhi) / w - kPi;
            area += clip.areaIn(p0, p1, z0, z1);
          }
        }
        for (int ch = 0; ch < 3; ++ch) acc[ch] += L[ch] * area;
        areaSum += area;
      }
    for (int ch = 0; ch < 3; ++ch) out[k][ch] = areaSum > 0 ? acc[ch] / areaSum : 0.0;
  });
  return out;
}

std::vector<std::array<double, 3>> boxFilteredTexels(const CubeMap& src, int n, const std::vector<TexelId>& texels) {
  const int m = src.size;
  std::vector<std::array<double, 3>> out;
  for (const TexelId& t : texels) {
    const double x0 = 2.0 * t.i / n - 1.0, x1 = 2.0 * (t.i + 1) / n - 1.0;
    const double y0 = 2.0 * t.j / n - 1.0, y1 = 2.0 * (t.j + 1) / n - 1.0;
    // The input texels that can meet c: one more on every side of those its corners fall in.
    auto first = [m](double a) { return std::max(0, int(std::floor((a + 1.0) * 0.5 * m)) - 1); };
    auto last = [m](double a) { return std::min(m - 1, int(std::floor((a + 1.0) * 0.5 * m)) + 1); };
    double acc[3] = {0, 0, 0}, omegaSum = 0;
    for (int sj = first(y0); sj <= last(y1); ++sj)
      for (int si = first(x0); si <= last(x1); ++si) {
        const double lo = std::max(x0, 2.0 * si / m - 1.0), hi = std::min(x1, 2.0 * (si + 1) / m - 1.0);
        const double bottom = std::max(y0, 2.0 * sj / m - 1.0), top = std::min(y1, 2.0 * (sj + 1) / m - 1.0);
        if (hi <= lo || top <= bottom) continue;
        const double omega = faceRectSolidAngle(lo, bottom, hi, top);
        const float* L = src.at(t.face, si, sj);
        for (int c = 0; c < 3; ++c) acc[c] += L[c] * omega;
        omegaSum += omega;
      }
    out.push_back({acc[0] / omegaSum, acc[1] / omegaSum, acc[2] / omegaSum});
  }
  return out;
}

}  // namespace envbake::reference
