// Cube inputs of any face size, baked at any cube_size: host/stages/cube_resample.cpp against the reference box filter
// (host/reference/resample.cpp), every specular level of a sun cube against the brute-force reference over the
// input's own texels, and the command line's bake and verify agreeing on six face files of sizes that are not
// powers of two (48, 80, 96, 384). Before the exact cube resample, a face size that was not cube_size times a
// power of two went through a point-sampled equirect, and a face-of-96 sun map baked at 64 was 8-29% off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "core/conventions.h"
#include "io/cube_layouts.h"
#include "stages/cube_resample.h"
#include "io/exr_writer.h"
#include "reference/resample.h"
#include "reference/specular.h"
#include "stages/specular.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

namespace {

// A sky gradient and a sun of 2 degrees radius, 1e4 times brighter than the sky, at texel centres: a few texels
// wide at every size tested, so that its energy decides the rough levels.
CubeMap sunCube(int m) {
  const Vec3 sun = normalize(Vec3{0.48, 0.55, -0.68});
  const double cosRadius = std::cos(2.0 * kPi / 180.0);
  CubeMap c(m);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const Vec3 d = normalize(cubeDirection(f, texelCoord(i, m), texelCoord(j, m)));
        const double sky = 0.4 + 0.6 * std::max(d.y, 0.0), s = dot(d, sun) > cosRadius ? 1e4 : 0.0;
        float* p = c.at(f, i, j);
        p[0] = float(0.6 * sky + s), p[1] = float(0.8 * sky + s), p[2] = float(1.0 * sky + 0.9 * s);
      }
  return c;
}

// Sizes that are not cube_size times a power of two, one that nests (128 -> 64, 32), and one smaller than the cube.
const std::vector<std::pair<int, int>> kSizes = {{48, 64}, {48, 32}, {80, 64}, {80, 32}, {96, 64}, {96, 32},
                                                 {96, 16}, {384, 64}, {384, 32}, {128, 64}, {128, 32}};

}  // namespace

TEST(CubeResample, MatchesTheReferenceBoxFilterAtAnySize) {
  for (const auto& [m, n] : kSizes) {
    const CubeMap src = sunCube(m), out = resampleCube(src, n);
    const auto ids = reference::texelSubset(n, 600, 16);
    const reference::TexelErrors e = reference::compareTexels(out, ids, reference::boxFilteredTexels(src, n, ids));
    const double energy = cubeEnergy(out) / cubeEnergy(src) - 1.0;
    std::printf("[ measured ] cube %d -> %d: relRMSE %.2e, worst %.2e, energy %+.2e\n", m, n, e.rel_rmse,
                e.max_rel_error, energy);
    EXPECT_LE(e.max_rel_error, 1e-6) << m << " -> " << n;
    EXPECT_LE(std::fabs(energy), 1e-6) << m << " -> " << n;
  }
}

TEST(CubeResample, TexelsNestOnlyByHalving) {
  EXPECT_TRUE(cubeTexelsNest(128, 32));
  EXPECT_TRUE(cubeTexelsNest(64, 64));
  EXPECT_FALSE(cubeTexelsNest(96, 32));  // 3: divides, but does not nest by halving
  EXPECT_FALSE(cubeTexelsNest(48, 64));
  EXPECT_FALSE(cubeTexelsNest(96, 64));
}

TEST(CubeInput, EveryLevelOfASunCubeAgainstTheReferenceAtAnySize) {
  for (const auto& [m, n0] : kSizes) {
    if (m == 384 && n0 == 32) continue;  // the slowest reference; 384 -> 64 covers the size
    const CubeMap cube = sunCube(m);
    const SpecularChain chain = bakeSpecularChain(runtime(), cubeToEquirect(cube, 4 * m), n0, {}, &cube);
    const reference::SourceTexels src = reference::sourceTexels(cube);
    for (const SpecularLevel& lv : chain.levels) {
      const int n = lv.cube.size;
      const auto ids = reference::texelSubset(n, 200, 16);
      const auto truth = lv.plan.alpha == 0 ? reference::boxFilteredTexels(cube, n, ids)
                                            : reference::prefilteredTexels(src, n, lv.plan.alpha, ids);
      const reference::TexelErrors e = reference::compareTexels(lv.cube, ids, truth);
      std::printf("[ measured ] faces of %d at cube_size %d, level %d (n %d): relRMSE %.3f%%, worst %.2f%%\n", m, n0,
                  lv.plan.level, n, 100 * e.rel_rmse, 100 * e.max_rel_error);
      EXPECT_LE(e.rel_rmse, lv.plan.level == 0 ? 1e-5 : 0.01) << m << " at " << n0 << ", level " << lv.plan.level;
      EXPECT_LE(e.max_rel_error, lv.plan.level == 0 ? 1e-5 : 0.05) << m << " at " << n0;
    }
  }
}

// Six EXR face files of face size 96, baked at 64 and 32 with every product, then `envbake verify`: the bake and
// the verifier read the same environment and agree with the reference.
TEST(CubeInput, OddSizeFaceFilesBakeAndVerify) {
  const auto dir = scratchFolder("odd_faces");
  const CubeMap cube = sunCube(96);
  for (int f = 0; f < 6; ++f)
    writeExrRgb((dir / ("sun_" + std::string(faceFileSuffix(f)) + ".exr")).string(), 96, 96, cube.at(f, 0, 0),
                ExrSettings{});
  std::ofstream(dir / "job.yaml") << "output_dir: out\njobs:\n"
                                     "  - {name: c64, input: {path: 'sun_{face}.exr', layout: faces}, cube_size: 64}\n"
                                     "  - {name: c32, input: {path: 'sun_{face}.exr', layout: faces}, cube_size: 32}\n";
  const CommandResult bake = runEnvbake("bake -q " + (dir / "job.yaml").string());
  ASSERT_EQ(bake.code, 0) << bake.output;
  for (const char* job : {"c64", "c32"}) {
    const CommandResult v = runEnvbake("verify " + (dir / "out" / job).string());
    EXPECT_EQ(v.code, 0) << job << ":\n" << v.output;
    std::ifstream mf(dir / "out" / job / "manifest.json");
    const auto m = nlohmann::json::parse(mf);
    const std::string how = m["products"]["specular"]["levels"][0]["method_detail"];
    EXPECT_NE(how.find("the input cube (96^2 faces) box-filtered"), std::string::npos) << how;
  }
}
