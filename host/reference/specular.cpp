// The lobe's integral over a source texel, W_s = integral over texel s of w(R . l) dl (specular.h).
//
// A texel is a rectangle of its parameter space: (u, v) of the equirect image, or face coordinates (a, b) of a cube
// face. A sub-rectangle of it has an exact solid angle:
//   equirect [u0, u1] x [v0, v1]: 2 pi (u1 - u0) (cos(pi v0) - cos(pi v1))      (theta = pi v, phi = 2 pi u - pi)
//   cube face [a0, a1] x [b0, b1]: faceRectSolidAngle (core/conventions.h), A(a0,b0) - A(a0,b1) - A(a1,b0) + A(a1,b1)
// and the point rule over it, w(R . d) omega with d its centre direction, has a relative error of about
// (size / scale)^2, where scale is the length over which w changes: about 2 alpha near R (the lobe is
// alpha^2 / (alpha^2 + theta^2 / 4)^2 in the angle theta to R) and theta further out (where w falls as theta^-4).
// So W_s sums the point rule over a quadtree of sub-rectangles: a rectangle with centre direction d and angular
// radius rho (the largest angle from d to a corner; a half of a rectangle's ranges has half its radius) is split
// into 2 x 2 halves of its parameter ranges while
//
//   kSplit rho > max(alpha, angle(R, d) - rho),        kSplit = 32,
//
// angle(R, d) - rho being a lower bound of the angle from R to the rectangle. Cells are then at most alpha / 32 in
// radius around R and about 1/32 of their distance from it further out (a point-rule error of about 0.04% on a
// lone bright texel three texels from R, tests/reference_specular_test.cpp), so a texel costs a few thousand
// cells at most, even for alpha = 1e-4 on a coarse source. A texel that is not split is the plain point rule over
// its stored centre and solid angle: every texel farther than (kSplit + 1) rho_s from R, and every texel when
// rho_s <= alpha / kSplit (w is resolved by the texel grid).
#include "reference/specular.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/parallel_for.h"

namespace envbake::reference {

namespace {

constexpr double kSplit = 32;
constexpr int kMaxDepth = 40;  // a cell 2^-40 of its texel is far below any alpha the levels use

// The angle between unit vectors, accurate for small angles too.
double angleBetween(Vec3 a, Vec3 b) { return 2.0 * std::asin(std::min(1.0, glm::length(a - b) / 2.0)); }

// A rectangle [x0, x1] x [y0, y1] of a texel's parameter space: (u, v) of the equirect image, or (a, b) of face `face`.
struct Rect {
  int face;
  double x0, y0, x1, y1;
};

Vec3 rectPoint(const SourceTexels& s, int face, double x, double y) {
  if (s.cube_size > 0) return glm::normalize(cubeDirection(face, x, y));
  // rotateY(equirectDirection(u, v), psi) is the direction of phi - psi: u - psi / 360.
  return equirectDirection(x - s.yaw_deg / 360.0, y);
}

double rectSolidAngle(const SourceTexels& s, const Rect& q) {
  if (s.cube_size > 0) return faceRectSolidAngle(q.x0, q.y0, q.x1, q.y1);
  return 2.0 * kPi * (q.x1 - q.x0) * (std::cos(kPi * q.y0) - std::cos(kPi * q.y1));
}

// The largest angle from direction d to a corner of q.
double rectRadius(const SourceTexels& s, const Rect& q, Vec3 d) {
  return std::max({angleBetween(d, rectPoint(s, q.face, q.x0, q.y0)), angleBetween(d, rectPoint(s, q.face, q.x1, q.y0)),
                   angleBetween(d, rectPoint(s, q.face, q.x0, q.y1)), angleBetween(d, rectPoint(s, q.face, q.x1, q.y1))});
}

Rect texelRect(const SourceTexels& s, size_t t) {
  if (s.cube_size > 0) {
    const int n = s.cube_size;
    const int face = int(t / (size_t(n) * n)), j = int(t / n % n), i = int(t % n);
    return {face, 2.0 * i / n - 1.0, 2.0 * j / n - 1.0, 2.0 * (i + 1) / n - 1.0, 2.0 * (j + 1) / n - 1.0};
  }
  const int w = s.width, h = s.height, j = int(t / w), i = int(t % w);
  return {0, double(i) / w, double(j) / h, double(i + 1) / w, double(j + 1) / h};
}

bool needsSplit(double theta, double radius, double alpha) {
  return kSplit * radius > std::max(alpha, theta - radius);
}

// Integral of w(R . l) over q, whose angular radius is about `radius`: the point rule over its quadtree (see the top
// of the file). A half of a rectangle's parameter ranges has about half its radius.
double lobeOverRect(const SourceTexels& s, const Rect& q, double radius, Vec3 r, double alpha, int depth) {
  const double xm = 0.5 * (q.x0 + q.x1), ym = 0.5 * (q.y0 + q.y1);
  const Vec3 d = rectPoint(s, q.face, xm, ym);
  if (depth >= kMaxDepth || !needsSplit(angleBetween(r, d), radius, alpha))
    return ggxLobe(glm::dot(r, d), alpha) * rectSolidAngle(s, q);
  const double h = 0.5 * radius;
  return lobeOverRect(s, {q.face, q.x0, q.y0, xm, ym}, h, r, alpha, depth + 1) +
         lobeOverRect(s, {q.face, xm, q.y0, q.x1, ym}, h, r, alpha, depth + 1) +
         lobeOverRect(s, {q.face, q.x0, ym, xm, q.y1}, h, r, alpha, depth + 1) +
         lobeOverRect(s, {q.face, xm, ym, q.x1, q.y1}, h, r, alpha, depth + 1);
}

}  // namespace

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
      s.radius.push_back(rectRadius(s, texelRect(s, s.dir.size() - 1), s.dir.back()));
      const float* p = img.at(i, j);
      s.rgb.push_back({p[0], p[1], p[2]});
    }
  }
  return s;
}

SourceTexels sourceTexels(const CubeMap& cube) {
  SourceTexels s;
  const int n = cube.size;
  s.cube_size = n;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        s.dir.push_back(glm::normalize(cubeDirection(f, texelCoord(i, n), texelCoord(j, n))));
        s.omega.push_back(cubeTexelSolidAngle(i, j, n));
        s.radius.push_back(rectRadius(s, texelRect(s, s.dir.size() - 1), s.dir.back()));
        const float* p = cube.at(f, i, j);
        s.rgb.push_back({p[0], p[1], p[2]});
      }
  return s;
}

std::array<double, 3> prefilteredRadiance(const SourceTexels& src, Vec3 r, double alpha) {
  if (alpha == 0 && src.cube_size > 0) {
    const int n = src.cube_size;
    const FaceCoord fc = directionToFace(r);
    const int i = std::clamp(int((fc.a + 1) / 2 * n), 0, n - 1), j = std::clamp(int((fc.b + 1) / 2 * n), 0, n - 1);
    return src.rgb[(size_t(fc.face) * n + j) * n + i];
  }
  if (alpha == 0) {
    const UV uv = directionToEquirect(rotateY(r, -src.yaw_deg));
    const int i = std::min(int(uv.u * src.width), src.width - 1), j = std::min(int(uv.v * src.height), src.height - 1);
    return src.rgb[size_t(j) * src.width + i];
  }
  double num[3] = {0, 0, 0}, den = 0;
  const bool areas = src.radius.size() == src.dir.size();
  for (size_t t = 0; t < src.dir.size(); ++t) {
    const double c = glm::dot(r, src.dir[t]);
    double w = ggxLobe(c, alpha) * src.omega[t];
    if (areas && src.radius[t] > alpha / kSplit) {
      // Within (kSplit + 1) radii of R the texel may need its area (cos x >= 1 - x^2 / 2 is a cheap first test).
      const double reach = (kSplit + 1) * src.radius[t];
      if (c > 1 - 0.5 * reach * reach && angleBetween(r, src.dir[t]) < reach)
        w = lobeOverRect(src, texelRect(src, t), src.radius[t], r, alpha, 0);
    }
    if (w == 0) continue;
    for (int k = 0; k < 3; ++k) num[k] += w * src.rgb[t][k];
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
