// The CPU reference of the specular levels itself (host/reference/specular.cpp): the lobe's integral over each source
// texel's area where the texel does not resolve it. A piecewise-constant source and the same source upsampled by
// nearest neighbour are one function on the sphere, so their references must agree; a constant map gives the
// constant; one bright texel gives the lobe's integral over that texel (a fine grid over its face coordinates)
// over the whole lobe's (a fine grid in the angle to R). Each case also shows what the old point rule (every
// texel at its centre: a SourceTexels without radii) gave.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/conventions.h"
#include "core/ggx_sampling.h"
#include "io/map_loader.h"
#include "reference/specular.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

namespace {

CubeMap upsample(const CubeMap& c, int k) {
  CubeMap out(c.size * k);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < out.size; ++j)
      for (int i = 0; i < out.size; ++i)
        for (int ch = 0; ch < 3; ++ch) out.at(f, i, j)[ch] = c.at(f, i / k, j / k)[ch];
  return out;
}

EquirectImage upsample(const EquirectImage& e, int k) {
  EquirectImage out;
  out.width = e.width * k, out.height = e.height * k, out.yaw_deg = e.yaw_deg;
  out.rgb.resize(out.texels() * 3);
  for (int j = 0; j < out.height; ++j)
    for (int i = 0; i < out.width; ++i)
      for (int ch = 0; ch < 3; ++ch) out.at(i, j)[ch] = e.at(i / k, j / k)[ch];
  return out;
}

reference::SourceTexels pointRule(reference::SourceTexels s) {
  s.radius.clear();
  return s;
}

double lum(const std::array<double, 3>& v) { return luminance(v[0], v[1], v[2]); }

// Fixed directions: uniform on the sphere from raw mt19937_64 draws (the same on every platform).
std::vector<Vec3> randomDirections(int count, uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<Vec3> d;
  for (int k = 0; k < count; ++k) {
    const double z = 2.0 * double(g() >> 11) / 9007199254740992.0 - 1.0;
    const double phi = 2.0 * kPi * double(g() >> 11) / 9007199254740992.0;
    const double s = std::sqrt(std::max(0.0, 1 - z * z));
    d.push_back({s * std::cos(phi), s * std::sin(phi), z});
  }
  return d;
}

// The brightest texel's centre, a corner and an edge midpoint of it, and random directions.
std::vector<Vec3> probeDirections(const CubeMap& c) {
  int bf = 0, bi = 0, bj = 0;
  double best = -1;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < c.size; ++j)
      for (int i = 0; i < c.size; ++i) {
        const float* p = c.at(f, i, j);
        if (luminance(p[0], p[1], p[2]) > best) best = luminance(p[0], p[1], p[2]), bf = f, bi = i, bj = j;
      }
  const int n = c.size;
  std::vector<Vec3> d = {glm::normalize(cubeDirection(bf, texelCoord(bi, n), texelCoord(bj, n))),
                         glm::normalize(cubeDirection(bf, 2.0 * bi / n - 1, 2.0 * bj / n - 1)),
                         glm::normalize(cubeDirection(bf, texelCoord(bi, n), 2.0 * (bj + 1) / n - 1))};
  for (const Vec3& r : randomDirections(13, 7)) d.push_back(r);
  return d;
}

struct Spread {
  double worst = 0;  // max over directions of |Y_k / Y_1 - 1|, over the upsampled copies k
};

// The references of a source and of its 2x and 4x nearest-neighbour copies at the given directions.
Spread spread(const std::vector<reference::SourceTexels>& copies, const std::vector<Vec3>& dirs, double alpha) {
  Spread s;
  for (const Vec3& r : dirs) {
    const double y1 = lum(reference::prefilteredRadiance(copies[0], r, alpha));
    for (size_t k = 1; k < copies.size(); ++k)
      s.worst = std::max(s.worst, std::fabs(lum(reference::prefilteredRadiance(copies[k], r, alpha)) / y1 - 1));
  }
  return s;
}

void expectConverged(const char* label, const std::vector<reference::SourceTexels>& copies,
                     const std::vector<Vec3>& dirs) {
  std::vector<reference::SourceTexels> old;
  for (const auto& c : copies) old.push_back(pointRule(c));
  for (double alpha : {0.001, 0.003, 0.01, 0.1}) {
    const Spread now = spread(copies, dirs, alpha), before = spread(old, dirs, alpha);
    std::printf("[ measured ] %s alpha %.3f: 1x vs 2x, 4x nearest copies differ by at most %.4f%% (point rule: %.2f%%)\n",
                label, alpha, 100 * now.worst, 100 * before.worst);
    EXPECT_LE(now.worst, 0.002) << label << " alpha " << alpha;
  }
}

}  // namespace

TEST(ReferenceSpecular, CubeSourceConvergesUnderNearestUpsampling) {
  const CubeMap c = loadMap(dataMap("StageEnvCube_64.exr")).cube;
  ASSERT_EQ(c.size, 64);
  const std::vector<reference::SourceTexels> copies = {reference::sourceTexels(c),
                                                       reference::sourceTexels(upsample(c, 2)),
                                                       reference::sourceTexels(upsample(c, 4))};
  expectConverged("StageEnvCube_64 (cube 64, 128, 256)", copies, probeDirections(c));
}

TEST(ReferenceSpecular, EquirectSourceConvergesUnderNearestUpsampling) {
  EquirectImage e = downsize(loadMap(dataMap("pedestrian_overpass_512.hdr")).image, 4);
  e.yaw_deg = 30;
  ASSERT_EQ(e.width, 128);
  const std::vector<reference::SourceTexels> copies = {reference::sourceTexels(e),
                                                       reference::sourceTexels(upsample(e, 2)),
                                                       reference::sourceTexels(upsample(e, 4))};
  // The sun's texel (as a cube direction through the brightest equirect texel) and random directions.
  size_t best = 0;
  for (size_t t = 0; t < copies[0].rgb.size(); ++t)
    if (lum(copies[0].rgb[t]) > lum(copies[0].rgb[best])) best = t;
  std::vector<Vec3> dirs = {copies[0].dir[best]};
  const int i = int(best % e.width), j = int(best / e.width);
  dirs.push_back(rotateY(equirectDirection(double(i) / e.width, double(j) / e.height), e.yaw_deg));
  for (const Vec3& r : randomDirections(13, 11)) dirs.push_back(r);
  dirs.push_back({0, 1, 0});  // the pole: every texel of the top row meets there
  expectConverged("pedestrian_overpass 128x64 yaw 30 (x1, x2, x4)", copies, dirs);
}

TEST(ReferenceSpecular, ConstantMapGivesTheConstant) {
  const std::array<double, 3> value = {1.5, 0.25, 3.0};
  CubeMap c(16);
  for (size_t t = 0; t < c.rgb.size(); ++t) c.rgb[t] = float(value[t % 3]);
  EquirectImage e;
  e.width = 32, e.height = 16, e.yaw_deg = 10;
  e.rgb.resize(e.texels() * 3);
  for (size_t t = 0; t < e.rgb.size(); ++t) e.rgb[t] = float(value[t % 3]);
  double worst = 0;
  for (const reference::SourceTexels& s : {reference::sourceTexels(c), reference::sourceTexels(e)})
    for (double alpha : {1e-4, 0.001, 0.01, 0.1, 1.0})
      for (const Vec3& r : randomDirections(8, 3)) {
        const auto v = reference::prefilteredRadiance(s, r, alpha);
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(v[k] / value[k] - 1));
      }
  std::printf("[ measured ] constant map: worst relative deviation %.2e\n", worst);
  EXPECT_LE(worst, 1e-12);
}

TEST(ReferenceSpecular, OneBrightTexelAgainstAFineIntegralOfTheLobe) {
  // Cube face 32, one texel of +Y lit: value(R) = W_lit / W_all, the lobe's integral over the lit texel over its
  // integral over the sphere. W_lit: a midpoint grid of g x g over the texel's face coordinates with the Jacobian
  // (1 + a^2 + b^2)^(-3/2); W_all: 2 pi times a midpoint grid in the angle theta to R of w(cos theta) sin theta,
  // finer where the lobe is (theta = 2 alpha tan(s), s uniform in [0, atan(pi / (2 alpha)))).
  const int n = 32, fi = 20, fj = 9;
  CubeMap c(n);
  for (int k = 0; k < 3; ++k) c.at(PY, fi, fj)[k] = 1.0f;
  const reference::SourceTexels src = reference::sourceTexels(c), old = pointRule(src);
  const double x0 = 2.0 * fi / n - 1, y0 = 2.0 * fj / n - 1, side = 2.0 / n;
  struct Place {
    const char* name;
    double a, b;
  };
  const Place places[] = {{"centre", x0 + side / 2, y0 + side / 2},
                          {"corner", x0, y0},
                          {"3 texels away", x0 + 3.5 * side, y0 + side / 2}};
  for (double alpha : {1e-4, 0.001, 0.01, 0.1}) {
    double all = 0;
    const int steps = 400000;
    const double smax = std::atan(kPi / (2 * alpha));
    for (int k = 0; k < steps; ++k) {
      const double s = (k + 0.5) / steps * smax, th = 2 * alpha * std::tan(s);
      const double dth = 2 * alpha / (std::cos(s) * std::cos(s)) * smax / steps;
      all += reference::ggxLobe(std::cos(th), alpha) * std::sin(th) * dth;
    }
    all *= 2 * kPi;
    EXPECT_NEAR(all / ggxLobeIntegral(alpha), 1.0, 1e-4) << alpha;
    for (const Place& p : places) {
      const Vec3 r = glm::normalize(cubeDirection(PY, p.a, p.b));
      const int g = 3000;
      double lit = 0;
      for (int v = 0; v < g; ++v)
        for (int u = 0; u < g; ++u) {
          const double a = x0 + (u + 0.5) / g * side, b = y0 + (v + 0.5) / g * side;
          const Vec3 d = cubeDirection(PY, a, b);
          const double len2 = glm::dot(d, d);
          lit += reference::ggxLobe(glm::dot(r, d) / std::sqrt(len2), alpha) / (len2 * std::sqrt(len2));
        }
      lit *= (side / g) * (side / g);
      const double truth = lit / all;
      const double got = reference::prefilteredRadiance(src, r, alpha)[1];
      const double before = reference::prefilteredRadiance(old, r, alpha)[1];
      std::printf("[ measured ] one lit texel (face 32), alpha %.4f, R at its %s: fine %.6g, reference %.6g (%+.4f%%), "
                  "point rule %.6g (%+.1f%%)\n",
                  alpha, p.name, truth, got, 100 * (got / truth - 1), before, 100 * (before / truth - 1));
      EXPECT_NEAR(got / truth, 1.0, 1e-3) << p.name << " alpha " << alpha;
    }
  }
}

TEST(ReferenceSpecular, CostOfTheAreaIntegral) {
  // A 256 cube (the StageEnvCube_64 upsampled): time per direction, area rule against the point rule.
  const CubeMap c = upsample(loadMap(dataMap("StageEnvCube_64.exr")).cube, 4);
  const reference::SourceTexels src = reference::sourceTexels(c), old = pointRule(src);
  const std::vector<Vec3> dirs = randomDirections(16, 5);
  for (double alpha : {1e-4, 0.001, 0.01, 0.1}) {
    double ms[2];
    for (int k = 0; k < 2; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      for (const Vec3& r : dirs) reference::prefilteredRadiance(k ? old : src, r, alpha);
      ms[k] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / dirs.size();
    }
    std::printf("[ measured ] cube 256 source, alpha %.4f: %.2f ms per direction (point rule %.2f ms)\n", alpha, ms[0],
                ms[1]);
  }
}
