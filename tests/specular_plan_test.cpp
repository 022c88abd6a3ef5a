// host/stages/specular_plan.cpp: the level planner on its own, without a device: the roughness mapping (each
// engine's, host/stages/roughness_mapping.h), the face sizes, level 0's method (the footprint only when level 0 is a
// mirror), forced methods and sample counts, the error estimate against the target, and the quadrature level never
// finer than the pyramid's base nor coarser than 8.
#include <gtest/gtest.h>

#include <cmath>

#include "stages/roughness_mapping.h"
#include "stages/specular_plan.h"

using namespace envbake;

namespace {

BrightSplitSummary remainder(double cv) {
  BrightSplitSummary b;
  b.remainder_cv = cv;
  return b;
}

}  // namespace

TEST(SpecularPlan, LevelsMapRoughnessLinearlyAndHalveTheFaces) {
  const auto plans = planSpecularLevels(256, 6, 256, remainder(1.0), SpecularSettings{});
  ASSERT_EQ(plans.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(plans[k].level, k);
    EXPECT_EQ(plans[k].face_size, 256 >> k);
    EXPECT_DOUBLE_EQ(plans[k].roughness, k / 5.0);
    EXPECT_DOUBLE_EQ(plans[k].alpha, plans[k].roughness * plans[k].roughness);
  }
  EXPECT_EQ(plans[0].method, LevelMethod::Footprint);
  EXPECT_EQ(planSpecularLevels(4, 1, 32, remainder(1.0), SpecularSettings{})[0].roughness, 0.0);  // one level
  EXPECT_EQ(planSpecularLevels(4, 5, 32, remainder(1.0), SpecularSettings{})[4].face_size, 1);   // never below 1
}

TEST(SpecularPlan, EveryAutoLevelMeetsTheTarget) {
  for (double cv : {0.0, 0.5, 2.0, 8.0})
    for (double target : {0.003, 0.01, 0.03}) {
      SpecularSettings s;
      s.error_target = target;
      for (const LevelPlan& p : planSpecularLevels(256, 6, 256, remainder(cv), s)) {
        if (p.level == 0) continue;
        EXPECT_NE(p.method, LevelMethod::Footprint);
        EXPECT_LE(p.estimated_error, target) << "cv " << cv << " target " << target << " level " << p.level;
        if (p.method != LevelMethod::Fis) {
          EXPECT_GE(p.quadrature_face_size, 8);
          EXPECT_LE(p.quadrature_face_size, 256);
        } else {
          EXPECT_GE(p.samples, 32);
          EXPECT_LE(p.samples, 4096);
        }
      }
    }
}

TEST(SpecularPlan, AFlatRemainderNeedsFewerDrawsThanAContrastyOne) {
  SpecularSettings fis;
  fis.method = SpecularMethod::Fis;
  const auto flat = planSpecularLevels(128, 5, 128, remainder(0.2), fis);
  const auto contrasty = planSpecularLevels(128, 5, 128, remainder(4.0), fis);
  for (int k = 1; k < 5; ++k) EXPECT_LT(flat[k].samples, contrasty[k].samples) << "level " << k;
}

TEST(SpecularPlan, ForcedMethodsAndSamplesAreObeyed) {
  SpecularSettings quad;
  quad.method = SpecularMethod::Quadrature;
  for (const LevelPlan& p : planSpecularLevels(64, 4, 64, remainder(1.0), quad)) {
    if (p.level == 0) continue;
    EXPECT_EQ(p.method, LevelMethod::Quadrature);
  }
  SpecularSettings samples;
  samples.samples = 512;
  for (const LevelPlan& p : planSpecularLevels(64, 4, 64, remainder(1.0), samples))
    if (p.level > 0) {
      EXPECT_EQ(p.method, LevelMethod::Fis);
      EXPECT_EQ(p.samples, 512);
    }
}

TEST(SpecularPlan, TheQuadratureLevelStaysInsideThePyramid) {
  // A small base: the quadrature level can be no finer than it, even where the target wants finer.
  SpecularSettings s;
  s.method = SpecularMethod::Quadrature;
  s.error_target = 1e-4;
  for (const LevelPlan& p : planSpecularLevels(32, 3, 32, remainder(1.0), s)) {
    if (p.level == 0) continue;
    EXPECT_LE(p.quadrature_face_size, 32);
  }
  // The roughest level of a big cube needs only a coarse level.
  const auto plans = planSpecularLevels(512, 7, 512, remainder(1.0), s);
  EXPECT_LT(plans.back().quadrature_face_size, 512);
}

TEST(SpecularPlan, EachLevelTakesTheMappingsRoughnessAndLevel0ALobeWhereItHasOne) {
  for (RoughnessMapping m : {RoughnessMapping::Filament, RoughnessMapping::Babylon, RoughnessMapping::Unity,
                             RoughnessMapping::Unreal}) {
    SpecularSettings s;
    s.roughness_mapping = m;
    const auto plans = planSpecularLevels(128, 8, 128, remainder(1.0), s);
    for (int k = 0; k < 8; ++k) {
      EXPECT_EQ(plans[k].roughness, levelRoughness(m, k, 8, 128)) << name(m) << " level " << k;
      EXPECT_EQ(plans[k].alpha, levelAlpha(m, k, 8, 128)) << name(m) << " level " << k;
      EXPECT_EQ(plans[k].face_size, 128 >> k);
      // Only a mirror level is the footprint filter; every level with a lobe is integrated and estimated.
      EXPECT_EQ(plans[k].method == LevelMethod::Footprint, plans[k].alpha == 0) << name(m) << " level " << k;
      if (plans[k].alpha > 0) {
        EXPECT_LE(plans[k].estimated_error, s.error_target) << name(m) << " level " << k;
      }
    }
  }
  // Unreal's level 0 of a 128 cube is r = 2^(-5/1.2): not the mirror.
  SpecularSettings unreal;
  unreal.roughness_mapping = RoughnessMapping::Unreal;
  const LevelPlan p0 = planSpecularLevels(128, 8, 128, remainder(1.0), unreal)[0];
  EXPECT_NEAR(p0.roughness, 0.0556811698837712, 1e-12);
  EXPECT_NE(p0.method, LevelMethod::Footprint);
}

// The window quadrature (host/stages/specular_window.h) takes the wide levels whose faces it tiles (64 and more), where
// it costs less than FIS or the full quadrature; never where a bright texel is wider than a quarter of the lobe (the
// kernel sums bright texels as points), nor when a method or a sample count is forced.
TEST(SpecularPlan, TheWideNarrowLevelsTakeTheWindow) {
  const auto plans = planSpecularLevels(256, 6, 256, remainder(1.4), SpecularSettings{});
  EXPECT_EQ(plans[1].method, LevelMethod::Window) << plans[1].why;
  EXPECT_EQ(plans[2].method, LevelMethod::Window) << plans[2].why;
  for (int k = 3; k < 6; ++k) EXPECT_NE(plans[k].method, LevelMethod::Window) << k << ": " << plans[k].why;
  BrightSplitSummary wide = remainder(1.4);
  wide.max_rho = 0.02;  // 4 rho = 0.08 > alpha 0.04 at level 1
  EXPECT_NE(planSpecularLevels(256, 6, 256, wide, SpecularSettings{})[1].method, LevelMethod::Window);
  SpecularSettings forced;
  forced.method = SpecularMethod::Quadrature;
  EXPECT_EQ(planSpecularLevels(256, 6, 256, remainder(1.4), forced)[1].method, LevelMethod::Quadrature);
}
