// host/stages/specular_window.cpp and kernels/specular.cl specular_window: the rings add up to the lobe, every texel
// that carries weight for a tile's texels is in its list (on every face, through the face rotations), a constant map
// stays constant, and on a real map the window is the full quadrature's result to within a fraction of its error
// against the brute-force reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/conventions.h"
#include "io/map_loader.h"
#include "reference/specular.h"
#include "stages/specular.h"
#include "stages/specular_window.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

namespace {

double ramp(float slope, float offset, double c) { return std::clamp(c * slope + offset, 0.0, 1.0); }
double ringWeight(const cl_float4& band, double c) { return ramp(band.s[2], band.s[3], c) - ramp(band.s[0], band.s[1], c); }

// Level tables as the host builds them for the kernel: directions and solid angles, values unused here.
std::vector<WindowLevel> geometryLevels(const std::vector<WindowRing>& rings) {
  std::vector<WindowLevel> levels;
  for (const WindowRing& r : rings) {
    WindowLevel l;
    l.face_size = r.face_size;
    const int np = r.face_size, texels = 6 * np * np;
    l.count = (texels + 15) / 16 * 16;
    l.planes.assign(size_t(7) * l.count, 0.0f);
    const std::vector<double> omega = faceTexelSolidAngles(np);
    for (int k = 0; k < texels; ++k) {
      const Vec3 d = glm::normalize(cubeDirection(k / (np * np), texelCoord(k % np, np), texelCoord(k / np % np, np)));
      const float v[4] = {float(d.x), float(d.y), float(d.z), float(omega[size_t(k % (np * np))])};
      for (int c = 0; c < 4; ++c) l.planes[size_t(c) * l.count + k] = v[c];
    }
    levels.push_back(std::move(l));
  }
  return levels;
}

}  // namespace

TEST(SpecularWindow, RingsAddUpToTheLobe) {
  for (const int np : {32, 64, 128})
    for (const double alpha : {0.02, 0.04, 0.16, 0.36}) {
      const std::vector<WindowRing> rings = windowRings(np, alpha);
      ASSERT_GE(rings.size(), 1u);
      EXPECT_EQ(rings.front().face_size, np);
      const WindowLists lists = windowLists(rings, geometryLevels(rings), 64);
      double worstSum = 0, worstNegative = 0;
      for (int s = 0; s <= 20000; ++s) {
        const double c = -1.0 + 2.0 * s / 20000;
        double sum = 0;
        for (const cl_float4& b : lists.bands) {
          sum += ringWeight(b, c);
          worstNegative = std::min(worstNegative, ringWeight(b, c));
        }
        worstSum = std::max(worstSum, std::fabs(sum - 1));
      }
      EXPECT_LE(worstSum, 1e-5) << np << " " << alpha;
      EXPECT_GE(worstNegative, -1e-6) << np << " " << alpha;
    }
}

// Every texel of every ring level whose weight is not 0 for some texel of a tile (ring weight > 0 and c > 0) is in that
// tile's list for the ring; checked on every tile of every face, the face's table read through its rotation.
TEST(SpecularWindow, ListsHoldEveryTexelThatCarriesWeight) {
  const int n = 32;
  const std::vector<WindowRing> rings = windowRings(16, 0.16);
  ASSERT_EQ(rings.size(), 2u);
  const std::vector<WindowLevel> levels = geometryLevels(rings);
  const WindowLists lists = windowLists(rings, levels, n);
  const int tiles = n / 8;
  size_t missing = 0, checked = 0;
  for (int face = 0; face < 6; ++face) {
    const float* table = lists.texels.data() + size_t(face) * 7 * lists.stride;
    for (int t = 0; t < tiles * tiles; ++t) {
      for (size_t r = 0; r < rings.size(); ++r) {
        std::vector<char> listed(size_t(lists.stride), 0);
        for (int e = lists.first[t * rings.size() + r]; e < lists.first[t * rings.size() + r + 1]; ++e)
          listed[size_t(lists.entries[size_t(e)])] = 1;
        const int first = r == 0 ? 0 : levels[0].count, last = first + 6 * rings[r].face_size * rings[r].face_size;
        for (int k = first; k < last; ++k) {
          if (table[3 * size_t(lists.stride) + k] <= 0) continue;  // padding
          const Vec3 d(table[k], table[size_t(lists.stride) + k], table[2 * size_t(lists.stride) + k]);
          bool weighs = false;
          for (int j = 8 * (t / tiles); j < 8 * (t / tiles) + 8 && !weighs; ++j)
            for (int i = 8 * (t % tiles); i < 8 * (t % tiles) + 8 && !weighs; ++i) {
              const double c = glm::dot(glm::normalize(cubeDirection(face, texelCoord(i, n), texelCoord(j, n))), d);
              weighs = c > 0 && ringWeight(lists.bands[r], c) > 0;
            }
          if (!weighs) continue;
          ++checked;
          if (!listed[size_t(k)]) ++missing;
        }
      }
    }
  }
  std::printf("[ measured ] window lists, face 32 from level 16: %zu texels with weight checked, %zu missing, %.0f "
              "listed per tile\n", checked, missing, lists.mean_terms);
  EXPECT_GT(checked, 0u);
  EXPECT_EQ(missing, 0u);
}

TEST(SpecularWindow, AConstantMapStaysConstant) {
  const EquirectImage img = constantMap(512, {0.25f, 0.5f, 1.0f});
  const SpecularSource src = prepareSpecularSource(runtime(), img, 128, brightThresholdOverMean(), maxBrightTexels());
  for (const double alpha : {0.04, 0.16}) {
    LevelPlan p;
    p.face_size = 64;
    p.alpha = alpha;
    p.method = LevelMethod::Window;
    p.quadrature_face_size = 32;
    const CubeMap c = bakeSpecularLevel(runtime(), src, p);
    double worst = 0;
    for (size_t t = 0; t < c.rgb.size(); ++t) worst = std::max(worst, std::fabs(c.rgb[t] / (0.25 * (1 << (t % 3))) - 1));
    std::printf("[ measured ] window on a constant map, alpha %.2f: worst relative error %.2e\n", alpha, worst);
    EXPECT_LE(worst, 1e-4) << alpha;
  }
}

// On the interior map with lamps (bright texels, summed as points) at cube 128: the window against the full quadrature
// over the same level, both against the reference on a texel subset.
TEST(SpecularWindow, TheFullQuadraturesResultInAFractionOfItsTerms) {
  const EquirectImage img = loadMap(dataMap("st_fagans_interior_512.hdr")).image;
  const SpecularSource src = prepareSpecularSource(runtime(), img, 128, brightThresholdOverMean(), maxBrightTexels());
  ASSERT_GT(src.bright_count, 0);
  const reference::SourceTexels ref = reference::sourceTexels(img);
  for (const double alpha : {0.04, 0.16}) {
    LevelPlan p;
    p.face_size = 64;
    p.alpha = alpha;
    const int np = alpha < 0.1 ? 64 : 32;  // alpha np 2.56 and 5.12, as the rule takes them
    p.quadrature_face_size = np;
    const auto ids = reference::texelSubset(64, 300, 8);
    const auto truth = reference::prefilteredTexels(ref, 64, alpha, ids);
    p.method = LevelMethod::Quadrature;
    double quadMs = 0, windowMs = 0;
    const reference::TexelErrors quad = reference::compareTexels(bakeSpecularLevel(runtime(), src, p, &quadMs), ids, truth);
    p.method = LevelMethod::Window;
    const reference::TexelErrors window =
        reference::compareTexels(bakeSpecularLevel(runtime(), src, p, &windowMs), ids, truth);
    std::printf("[ measured ] st_fagans 512, face 64, alpha %.2f from level %d: window relRMSE %.3f%% (worst %.2f%%) in "
                "%.0f ms with %.0f terms, full quadrature %.3f%% (worst %.2f%%) in %.0f ms with %d\n",
                alpha, np, 100 * window.rel_rmse, 100 * window.max_rel_error, windowMs, windowTerms(np, 64, alpha),
                100 * quad.rel_rmse, 100 * quad.max_rel_error, quadMs, 6 * np * np);
    EXPECT_LE(window.rel_rmse, 0.01) << alpha;
    EXPECT_LE(window.max_rel_error, 0.05) << alpha;
    EXPECT_LE(window.rel_rmse, 1.5 * quad.rel_rmse + 0.0005) << alpha;
  }
}
