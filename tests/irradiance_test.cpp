// The irradiance cube (host/stages/irradiance.cpp, on the device) against the brute-force CPU reference
// (host/reference/sh9.cpp), and SH9's error against the cube.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stages/irradiance.h"
#include "io/map_loader.h"
#include "reference/sh9.h"
#include "core/stopwatch.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

namespace {
IrradianceResult bakeAndReport(const EquirectImage& img, const char* label, double* cubeErr) {
  IrradianceSettings s;
  s.sh_window = ShWindow::Auto;
  const IrradianceResult r = bakeIrradiance(runtime(), img, s);
  const Stopwatch sw;
  const std::vector<double> ref = reference::irradianceCube(reference::sourceTexels(img), r.cube.size);
  const double refS = sw.seconds();
  const ErrorStats e = compareLuminance(r.cube.rgb, ref, 0.01);
  *cubeErr = e.rel_rmse;
  std::printf("[ measured ] irradiance %s %dx%d: cube relRMSE %.4f%% (worst %.3f%%, %d bright texels), %.0f ms; "
              "SH9 relRMSE %.2f%%, worst %.1f%%, most negative %.3g (mean %.3g); window w %.3g: %.2f%%, worst %.1f%%, "
              "most negative %.3g; SH %.0f ms; reference %.1f s\n",
              label, img.width, img.height, 100 * e.rel_rmse, 100 * e.max_rel_error, r.bright_texels, r.cube_ms,
              100 * r.sh_error.rel_rmse, 100 * r.sh_error.max_rel_error, r.sh_error.most_negative, r.sh_error.mean,
              r.window_cutoff, 100 * r.sh_error_windowed.rel_rmse, 100 * r.sh_error_windowed.max_rel_error,
              r.sh_error_windowed.most_negative, r.sh_ms, refS);
  return r;
}
}  // namespace

TEST(Irradiance, EveryRealMapMatchesTheReference) {
  for (const std::string& name : equirectMaps()) {
    const EquirectImage img = loadMap(dataMap(name)).image;
    double err = 0;
    const IrradianceResult r = bakeAndReport(img, name.c_str(), &err);
    EXPECT_LE(err, 0.005) << name;
    for (float v : r.cube.rgb) ASSERT_TRUE(std::isfinite(v) && v >= 0) << name;
    EXPECT_GE(r.sh_error_windowed.most_negative, 0.0) << name;  // auto window
  }
}

TEST(Irradiance, FurnaceIsExactAndSh9IsTheConstant) {
  const EquirectImage img = constantMap(1024, {0.25f, 0.5f, 1.0f});
  const IrradianceResult r = bakeIrradiance(runtime(), img, {});
  double worst = 0;
  for (size_t t = 0; t < r.cube.rgb.size(); ++t) {
    const double want = t % 3 == 0 ? 0.25 : t % 3 == 1 ? 0.5 : 1.0;
    worst = std::max(worst, std::fabs(r.cube.rgb[t] / want - 1.0));
  }
  std::printf("[ measured ] irradiance furnace: worst %.2e, SH9 relRMSE %.2e\n", worst, r.sh_error.rel_rmse);
  EXPECT_LE(worst, 1e-4);
  EXPECT_LE(r.sh_error.rel_rmse, 1e-4);
  for (int b = 1; b < 9; ++b) EXPECT_LE(std::fabs(r.radiance[b][2]), 1e-5 * r.radiance[0][2]);
}

TEST(Irradiance, SingleSunShowsSh9OvershootAndNegativeLobe) {
  // A point sun 10^5 times a dim sky: SH9 rings, undershoots below zero on the far side, and the error says so.
  const EquirectImage img = pointMap(256, 1e5f, 0.01f, 40, 30);
  double err = 0;
  const IrradianceResult r = bakeAndReport(img, "point sun", &err);
  EXPECT_LE(err, 0.005);
  EXPECT_LT(r.sh_error.most_negative, 0.0);
  EXPECT_GT(r.sh_error.rel_rmse, 0.03);
  EXPECT_GE(r.sh_error_windowed.most_negative, 0.0);
  EXPECT_GT(r.window_cutoff, 1.0);
}

// When a job bakes both, the irradiance pass filters the specular chain's prepared source (its bright texels and the
// 32^2 level of its pyramid) instead of preparing its own: the same accuracy against the reference, less work.
TEST(Irradiance, TheSpecularPreparationServesItEquallyWell) {
  for (const std::string& name : {std::string("pedestrian_overpass_512.hdr"), std::string("st_fagans_interior_512.hdr"),
                                  std::string("venice_sunset_512.hdr")}) {
    const EquirectImage img = loadMap(dataMap(name)).image;
    const SpecularSource src = prepareSpecularSource(runtime(), img, 128, brightThresholdOverMean(), maxBrightTexels());
    ASSERT_TRUE(irradianceCanShare(src));
    const IrradianceResult own = bakeIrradiance(runtime(), img, {}), shared = bakeIrradiance(runtime(), img, {}, nullptr, &src);
    EXPECT_FALSE(own.shared_preparation);
    EXPECT_TRUE(shared.shared_preparation);
    const std::vector<double> ref = reference::irradianceCube(reference::sourceTexels(img), own.cube.size);
    const ErrorStats eo = compareLuminance(own.cube.rgb, ref, 0.01), es = compareLuminance(shared.cube.rgb, ref, 0.01);
    std::printf("[ measured ] irradiance %s: own preparation relRMSE %.4f%% (%.0f ms), shared %.4f%% (%.0f ms)\n",
                name.c_str(), 100 * eo.rel_rmse, own.cube_ms, 100 * es.rel_rmse, shared.cube_ms);
    EXPECT_LE(es.rel_rmse, 0.005) << name;
    EXPECT_LE(std::fabs(es.rel_rmse - eo.rel_rmse), 1e-4) << name;
    // What the bake keeps of the source after the chain, the pyramid from 32 down, gives the same cube exactly.
    const SpecularSource tail = pyramidTail(runtime(), src, 32);
    EXPECT_EQ(tail.pyramid_sizes.front(), 32);
    EXPECT_EQ(bakeIrradiance(runtime(), img, {}, nullptr, &tail).cube.rgb, shared.cube.rgb) << name;
  }
}
