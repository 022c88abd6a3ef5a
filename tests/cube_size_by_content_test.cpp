// cube_size: auto by content (host/stages/cube_size_by_content.h): the magnification error, the search, and on the
// device that a soft map comes out smaller than a sun map of the same resolution while every level of its chain
// stays within the target of the chain at the cap.
#include <gtest/gtest.h>

#include "core/conventions.h"
#include "stages/cube_size_by_content.h"
#include "stages/specular.h"
#include "stages/specular_plan.h"
#include "test_support.h"

namespace envbake {
namespace {

CubeMap filled(int n, float v) {
  CubeMap c(n);
  std::fill(c.rgb.begin(), c.rgb.end(), v);
  return c;
}

TEST(CubeSizeByContent, AConstantCubeMagnifiesExactlyAndGoesToTheSmallestSize) {
  const CubeMap c = filled(32, 2.5f);
  EXPECT_EQ(magnificationError(filled(4, 2.5f), c), 0.0);
  const CubeSizeChoice choice = chooseCubeSizeByContent(c, 4, 0.005);
  EXPECT_EQ(choice.face_size, 4);
  ASSERT_EQ(choice.trials.size(), 3u);  // 16, 8, 4
  for (const CubeSizeTrial& t : choice.trials) EXPECT_LT(t.rel_rmse, 1e-7) << t.face_size;
}

TEST(CubeSizeByContent, ASingleBrightTexelKeepsTheCap) {
  CubeMap c = filled(32, 1.0f);
  for (int ch = 0; ch < 3; ++ch) c.at(4, 10, 20)[ch] = 1e4f;
  const CubeSizeChoice choice = chooseCubeSizeByContent(c, 1, 0.005);
  EXPECT_EQ(choice.face_size, 32);
  ASSERT_EQ(choice.trials.size(), 1u);  // the search stops at the first size that fails
  EXPECT_GT(choice.trials[0].rel_rmse, 0.5);
}

// A field linear in the direction, Y = 1 + 0.5 y, continuous across the seams: the seamless read of a 16 cube
// at a 64 cube's texel centres is close, the largest error at the face corners.
CubeMap ramp(int n) {
  CubeMap c(n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 d = glm::normalize(cubeDirection(f, texelCoord(i, n), texelCoord(j, n)));
        for (int ch = 0; ch < 3; ++ch) c.at(f, i, j)[ch] = float(1.0 + 0.5 * d.y);
      }
  return c;
}

TEST(CubeSizeByContent, ASmoothFieldIsReadBackAcrossTheSeams) {
  const double e = magnificationError(ramp(16), ramp(64));
  EXPECT_GT(e, 0.0);
  EXPECT_LT(e, 0.002);
  std::printf("1 + 0.5 y: 16^2 read at 64^2, relRMSE %.4f%%\n", 100 * e);
}

ProceduralSpec overcast(bool sun) {
  ProceduralSpec s;
  s.width = 512;
  s.zenith = {0.6f, 0.62f, 0.66f};
  s.horizon = s.ground = {1.0f, 1.0f, 1.0f};
  s.sun_radiance = sun ? Rgb{50000.0f, 50000.0f, 50000.0f} : Rgb{0.0f, 0.0f, 0.0f};
  return s;
}

struct Baked {
  SpecularSource src;
  SpecularChain chain;
};

Baked bake(const EquirectImage& img, int cap, const SpecularSettings& s, const CubeSizeSearch* search) {
  Baked b;
  b.src = prepareSpecularSource(test::runtime(), img, cap, brightThresholdOverMean(), maxBrightTexels(), nullptr, 0,
                                search);
  b.chain = bakeSpecularChain(test::runtime(), b.src, contentChainSettings(s, s.levels, cap, b.src.n0));
  if (search) sizeChainByContent(test::runtime(), s, s.levels, cap, b.src, b.chain);
  return b;
}

TEST(CubeSizeByContent, ASoftSkyShrinksWhileASunSkyKeepsTheCapAndEveryLevelStaysWithinTheTarget) {
  const int cap = autoCubeSize(512);  // 128
  SpecularSettings s;
  s.levels = specularLevelCount(cap, s.min_face_size);  // 5: the chain keeps the cap's count
  const CubeSizeSearch search{1 << (s.levels - 1), kCubeSizeErrorShare * s.error_target};
  const EquirectImage sunny = generateProcedural(test::runtime(), overcast(true));
  EXPECT_EQ(bake(sunny, cap, s, &search).src.n0, cap);

  const EquirectImage soft = generateProcedural(test::runtime(), overcast(false));
  const Baked small = bake(soft, cap, s, &search), full = bake(soft, cap, s, nullptr);
  // Level 0 passes at 16, the smallest a 5-level chain allows; its 1^2 level 4 does not, so the size rises to 64.
  for (const CubeSizeTrial& t : small.src.size_choice.tail_trials)
    std::printf("small levels at %d: relRMSE %.4f%%\n", t.face_size, 100 * t.rel_rmse);
  EXPECT_EQ(small.src.n0, 64);
  const CubeSizeChoice& c = small.src.size_choice;
  ASSERT_EQ(c.trials.size(), 3u);
  for (const CubeSizeTrial& t : c.trials) EXPECT_LE(t.rel_rmse, search.limit) << t.face_size;
  ASSERT_EQ(c.tail_trials.size(), 3u);  // 16, 32 fail; 64 passes
  EXPECT_GT(c.tail_trials[1].rel_rmse, search.limit);
  EXPECT_LE(c.tail_trials[2].rel_rmse, search.limit);
  ASSERT_EQ(small.chain.levels.size(), full.chain.levels.size());
  for (size_t k = 0; k < full.chain.levels.size(); ++k) {
    const double e = magnificationError(small.chain.levels[k].cube, full.chain.levels[k].cube);
    EXPECT_LE(e, search.limit) << "level " << k;
    EXPECT_EQ(small.chain.levels[k].plan.roughness, full.chain.levels[k].plan.roughness) << "level " << k;
    std::printf("level %zu: %d^2 against %d^2, relRMSE %.4f%%\n", k, small.chain.levels[k].cube.size,
                full.chain.levels[k].cube.size, 100 * e);
  }
}

}  // namespace
}  // namespace envbake
