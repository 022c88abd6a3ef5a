// The specular chain on the device (kernels/specular.cl, host/stages/specular.cpp) against the brute-force CPU reference
// (host/reference/specular.cpp): furnace, downsized real maps with and without a sun, edges and corners, and the
// places where methods break (roughness 0 and 1, one level, 1x1 and 2x2 cubes, a black map).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/conventions.h"
#include "core/ggx_sampling.h"
#include "io/map_loader.h"
#include "reference/specular.h"
#include "stages/specular.h"
#include "test_support.h"
#include "tools/studio_map.h"

using namespace envbake;
using namespace envbake::test;

namespace {

void expectFinite(const SpecularChain& c, const char* label) {
  for (const SpecularLevel& lv : c.levels)
    for (float v : lv.cube.rgb) ASSERT_TRUE(std::isfinite(v) && v >= 0) << label << " level " << lv.plan.level;
}

bool onEdge(int i, int j, int n) { return i == 0 || j == 0 || i == n - 1 || j == n - 1; }

struct LevelError {
  double rel_rmse = 0, worst = 0, worst_edge = 0;
};

// Luminance errors of every texel of level k against the reference; worst relative to max(Y_true, 1% of the mean).
LevelError compareLevel(const SpecularLevel& lv, const reference::SourceTexels& src) {
  const int n = lv.cube.size;
  const std::vector<double> ref = reference::prefilteredLevel(src, n, lv.plan.alpha);
  const ErrorStats all = compareLuminance(lv.cube.rgb, ref, 0.01);
  LevelError e{all.rel_rmse, all.max_rel_error, 0};
  const double mean = all.mean_truth;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (!onEdge(i, j, n)) continue;
        const size_t t = lv.cube.texelIndex(f, i, j);
        const double yr = luminance(ref[3 * t], ref[3 * t + 1], ref[3 * t + 2]);
        const float* v = lv.cube.at(f, i, j);
        e.worst_edge = std::max(e.worst_edge, std::fabs(luminance(v[0], v[1], v[2]) - yr) / std::max(yr, 0.01 * mean));
      }
  return e;
}

void checkAgainstReference(const std::string& name, int factor, int cube, const SpecularSettings& s = {}) {
  const EquirectImage img = downsize(loadMap(dataMap(name)).image, factor);
  const SpecularChain chain = bakeSpecularChain(runtime(), img, cube, s);
  expectFinite(chain, name.c_str());
  const reference::SourceTexels src = reference::sourceTexels(img);
  std::printf("[ measured ] %s %dx%d cube %d: %zu bright texels (%.1f%% of the energy)\n", name.c_str(), img.width,
              img.height, cube, chain.bright.texels, 100 * chain.bright.energy_fraction);
  for (size_t k = 1; k < chain.levels.size(); ++k) {
    const SpecularLevel& lv = chain.levels[k];
    const LevelError e = compareLevel(lv, src);
    std::printf("[ measured ]   level %zu n %d alpha %.4f %s (%d): relRMSE %.3f%%, worst %.2f%%, worst edge %.2f%%, "
                "estimate %.3f%%, %.1f ms\n",
                k, lv.cube.size, lv.plan.alpha, envbake::name(lv.plan.method),
                lv.plan.method == LevelMethod::Fis ? lv.plan.samples : lv.plan.quadrature_face_size, 100 * e.rel_rmse,
                100 * e.worst, 100 * e.worst_edge, 100 * lv.plan.estimated_error, lv.kernel_ms);
    EXPECT_LE(e.rel_rmse, 0.02) << name << " level " << k;
    EXPECT_LE(e.worst, 0.10) << name << " level " << k;
  }
}

// Level lv against the reference on a subset of about `count` of its texels (every texel of faces up to 8, edges and
// corners included); compared: how many.
reference::TexelErrors subsetErrors(const SpecularLevel& lv, const reference::SourceTexels& src, size_t count,
                                    size_t& compared) {
  const auto ids = reference::texelSubset(lv.cube.size, count, 8);
  compared = ids.size();
  return reference::compareTexels(lv.cube, ids, reference::prefilteredTexels(src, lv.cube.size, lv.plan.alpha, ids));
}

}  // namespace

TEST(Specular, FurnaceEveryLevelEveryMethod) {
  const EquirectImage img = constantMap(128, {0.25f, 0.5f, 1.0f});
  for (const SpecularMethod method : {SpecularMethod::Auto, SpecularMethod::Fis, SpecularMethod::Quadrature}) {
    SpecularSettings s;
    s.method = method;
    const SpecularChain c = bakeSpecularChain(runtime(), img, 32, s);
    ASSERT_EQ(c.levels.size(), 3u);
    double worst = 0;
    for (const SpecularLevel& lv : c.levels)
      for (size_t t = 0; t < lv.cube.rgb.size(); ++t) {
        const double want = t % 3 == 0 ? 0.25 : t % 3 == 1 ? 0.5 : 1.0;
        worst = std::max(worst, std::fabs(lv.cube.rgb[t] / want - 1.0));
      }
    std::printf("[ measured ] furnace, method %s: worst relative error %.2e\n", envbake::name(method), worst);
    EXPECT_LE(worst, 1e-4) << envbake::name(method);
  }
}

TEST(Specular, SunMapAgainstReference) { checkAgainstReference("pedestrian_overpass_512.hdr", 2, 64); }
TEST(Specular, OvercastMapAgainstReference) { checkAgainstReference("potsdamer_platz_512.hdr", 2, 64); }
TEST(Specular, InteriorLampsAgainstReference) { checkAgainstReference("st_fagans_interior_512.hdr", 2, 64); }
TEST(Specular, NightAgainstReference) { checkAgainstReference("dikhololo_night_512.hdr", 2, 64); }
TEST(Specular, SunsetAgainstReference) { checkAgainstReference("venice_sunset_512.hdr", 2, 64); }
TEST(Specular, ForestExrAgainstReference) { checkAgainstReference("blender_world_forest_512.exr", 2, 64); }
TEST(Specular, LatlongExrAgainstReference) { checkAgainstReference("KernerEnvLatLong_512.exr", 2, 64); }

TEST(Specular, ForcedMethodsAgainstReferenceOnTheSunMap) {
  for (const SpecularMethod method : {SpecularMethod::Fis, SpecularMethod::Quadrature}) {
    SpecularSettings s;
    s.method = method;
    checkAgainstReference("pedestrian_overpass_512.hdr", 4, 32, s);
  }
}

// A lobe narrower than a texel of an equirect source at the cube's resolution (an engine mapping's first levels): FIS
// reads the equirect's own texels, the function the reference integrates. The cube resampled from it is another
// piecewise-constant function, and under such a lobe that difference is the whole error. Turned by a yaw, and on a
// subset that holds the poles (the +-Y face centres), where the kernel places draws by their own angles.
TEST(Specular, ANarrowLobeReadsTheEquirectsOwnTexels) {
  EquirectImage img = loadMap(dataMap("blender_world_forest_512.exr")).image;  // 512 x 256: source face 128
  img.yaw_deg = 37;
  SpecularSource src = prepareSpecularSource(runtime(), img, 128, brightThresholdOverMean(), maxBrightTexels());
  ASSERT_TRUE(src.base_at_source);
  ASSERT_EQ(src.source_width, 512);
  const reference::SourceTexels ref = reference::sourceTexels(img);
  for (const double alpha : {0.001, 0.004}) {  // below 2 pi / 512 = 0.0123, the bound where source reads start
    LevelPlan p;
    p.face_size = 128;
    p.alpha = alpha;
    p.method = LevelMethod::Fis;
    p.samples = 512;
    const auto ids = reference::texelSubset(128, 150);
    const auto truth = reference::prefilteredTexels(ref, 128, alpha, ids);
    const reference::TexelErrors own = reference::compareTexels(bakeSpecularLevel(runtime(), src, p), ids, truth);
    const int width = src.source_width;
    src.source_width = 0;  // the base's texels instead, as before
    const reference::TexelErrors base = reference::compareTexels(bakeSpecularLevel(runtime(), src, p), ids, truth);
    src.source_width = width;
    std::printf("[ measured ] forest 512 turned 37 deg, cube 128, alpha %.3f: relRMSE %.3f%% (worst %.2f%%) reading the "
                "equirect, %.3f%% (worst %.2f%%) reading the base\n",
                alpha, 100 * own.rel_rmse, 100 * own.max_rel_error, 100 * base.rel_rmse, 100 * base.max_rel_error);
    EXPECT_LE(own.rel_rmse, 0.01) << alpha;
    EXPECT_LT(own.rel_rmse, 0.5 * base.rel_rmse) << alpha;
  }
}

// The full-resolution sun map at the default cube size: a subset of texels per level (edges and corners included),
// since the reference costs every source texel for every texel compared.
TEST(Specular, FullResolutionSunMapSubset) {
  ENVBAKE_FULL_SIZE_MAP(path, "pedestrian_overpass_1k.hdr");
  const EquirectImage img = loadMap(path).image;
  const SpecularChain chain = bakeSpecularChain(runtime(), img, autoCubeSize(img.width), {});
  ASSERT_EQ(chain.levels.size(), 6u);
  expectFinite(chain, "full");
  const reference::SourceTexels src = reference::sourceTexels(img);
  for (size_t k = 1; k < chain.levels.size(); ++k) {
    const SpecularLevel& lv = chain.levels[k];
    size_t compared = 0;
    const reference::TexelErrors e = subsetErrors(lv, src, 400, compared);
    std::printf("[ measured ] full-resolution sun map level %zu n %d %s: relRMSE %.3f%%, worst %.2f%% over %zu texels\n",
                k, lv.cube.size, envbake::name(lv.plan.method), 100 * e.rel_rmse, 100 * e.max_rel_error, compared);
    EXPECT_LE(e.rel_rmse, 0.02) << k;
    EXPECT_LE(e.max_rel_error, 0.10) << k;
  }
}

// Issue 16's hard case: a studio whose soft boxes, 5 to 15 times the mean over about 5% of the sphere, sit under the
// bright-texel threshold, so the remainder keeps their contrast. Level 1 must meet the accuracy targets (relRMSE
// within 1%, no texel more than 5% off) with hundreds of draws, not thousands, and the rule's estimate must bound
// the error it measures at every level.
TEST(Specular, SoftBoxStudioWithoutThousandsOfDraws) {
  const EquirectImage img = makeStudioMap(1024);
  const StudioMapStats st = studioMapStats(img);
  EXPECT_GT(st.sphere_share_over_5x_mean, 0.04);
  EXPECT_LT(st.max_over_mean, brightThresholdOverMean());
  const SpecularChain chain = bakeSpecularChain(runtime(), img, 256, {});
  ASSERT_EQ(chain.levels.size(), 6u);
  expectFinite(chain, "studio");
  EXPECT_EQ(chain.bright.texels, 0u);
  const LevelPlan& one = chain.levels[1].plan;
  EXPECT_TRUE(one.method != LevelMethod::Fis || one.samples <= 512) << one.why;
  const reference::SourceTexels src = reference::sourceTexels(img);
  for (size_t k = 1; k < chain.levels.size(); ++k) {
    const SpecularLevel& lv = chain.levels[k];
    size_t compared = 0;
    const reference::TexelErrors e = subsetErrors(lv, src, 300, compared);
    std::printf("[ measured ] studio level %zu n %d %s (%d): relRMSE %.3f%% (estimate %.3f%%), worst %.2f%% over %zu "
                "texels, %.0f ms\n",
                k, lv.cube.size, envbake::name(lv.plan.method),
                lv.plan.method == LevelMethod::Fis ? lv.plan.samples : lv.plan.quadrature_face_size, 100 * e.rel_rmse,
                100 * lv.plan.estimated_error, 100 * e.max_rel_error, compared, lv.kernel_ms);
    EXPECT_LE(e.rel_rmse, 0.01) << k;
    EXPECT_LE(e.rel_rmse, lv.plan.estimated_error) << k;
    EXPECT_LE(e.max_rel_error, 0.05) << k;
  }
}

TEST(Specular, StableAtTheEdgesOfItsRange) {
  const EquirectImage sun = downsize(loadMap(dataMap("pedestrian_overpass_512.hdr")).image, 8);
  EquirectImage black = sun;
  std::fill(black.rgb.begin(), black.rgb.end(), 0.0f);
  for (const SpecularMethod method : {SpecularMethod::Auto, SpecularMethod::Fis, SpecularMethod::Quadrature}) {
    for (int cube : {1, 2, 4}) {
      for (int levels : {1, 2, 3}) {
        SpecularSettings s;
        s.method = method;
        s.levels = levels;
        s.min_face_size = 1;
        const SpecularChain c = bakeSpecularChain(runtime(), sun, cube, s);
        ASSERT_EQ(int(c.levels.size()), levels);
        expectFinite(c, "sun");
        EXPECT_DOUBLE_EQ(c.levels.back().plan.roughness, levels > 1 ? 1.0 : 0.0);
        const SpecularChain b = bakeSpecularChain(runtime(), black, cube, s);
        for (const SpecularLevel& lv : b.levels)
          for (float v : lv.cube.rgb) ASSERT_EQ(v, 0.0f) << envbake::name(method) << " black map level " << lv.plan.level;
      }
    }
  }
}

TEST(Specular, LevelCountAndAutoCubeSize) {
  EXPECT_EQ(specularLevelCount(256, 8), 6);
  EXPECT_EQ(specularLevelCount(8, 8), 1);
  EXPECT_EQ(specularLevelCount(4, 8), 1);
  EXPECT_EQ(specularLevelCount(1, 1), 1);
  EXPECT_EQ(autoCubeSize(1024), 256);
  EXPECT_EQ(autoCubeSize(4096), 1024);
  EXPECT_EQ(autoCubeSize(2048), 512);
  EXPECT_EQ(autoCubeSize(128), 32);
  EXPECT_EQ(autoCubeSize(4), 1);
}

TEST(Specular, LobeNormaliserAndHorizonFraction) {
  // With n = v, alpha^2 / (1 + alpha^2) of the GGX draws fall below the horizon.
  for (double alpha : {0.04, 0.36, 1.0}) {
    const int count = 1 << 14;
    const double kept = double(ggxLobeSamples(count, alpha).size()) / count;
    EXPECT_NEAR(1.0 - kept, alpha * alpha / (1 + alpha * alpha), 1e-3) << alpha;
    // The normaliser against the reference lobe integrated on a fine grid in c.
    double sum = 0;
    const int steps = 2000000;
    for (int k = 0; k < steps; ++k) sum += reference::ggxLobe((k + 0.5) / steps, alpha);
    EXPECT_NEAR(ggxLobeIntegral(alpha) / (2 * kPi * sum / steps), 1.0, 1e-4) << alpha;
  }
}
