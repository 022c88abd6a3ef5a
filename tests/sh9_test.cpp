// SH9 projection on the device (kernels/sh9.cl) against the brute-force CPU reference (host/reference/sh9.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "io/map_loader.h"
#include "reference/sh9.h"
#include "stages/sh9.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

TEST(Sh9, EveryRealMapAtFullResolutionMatchesTheReference) {
  for (const std::string& name : equirectMaps()) {
    const EquirectImage img = loadMap(dataMap(name)).image;
    double ms = 0;
    const Sh9 dev = projectSh9(runtime(), img, &ms);
    const auto ref = reference::projectSh9(reference::sourceTexels(img));
    double worst = 0;
    for (int b = 0; b < 9; ++b)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(dev[b][c] - ref[b][c]) / std::fabs(ref[0][c]));
    std::printf("[ measured ] SH9 %s: max |device - reference| / |L00| %.2e, kernel %.1f ms\n", name.c_str(), worst, ms);
    EXPECT_LE(worst, 1e-4) << name;
  }
}

TEST(Sh9, ConstantMapHasOnlyTheConstantTerm) {
  // The texel-centre rule leaves l > 0 terms of order 1 / height^2 (3e-5 of L00 at 256x128, 2e-6 at 1024x512).
  const EquirectImage img = constantMap(1024, {0.5f, 1.0f, 2.0f});
  const Sh9 sh = projectSh9(runtime(), img);
  for (int c = 0; c < 3; ++c) {
    const double v = c == 0 ? 0.5 : c == 1 ? 1.0 : 2.0;
    EXPECT_NEAR(sh[0][c] / (v * 0.282095 * 4 * kPi), 1.0, 1e-5);
    for (int b = 1; b < 9; ++b) EXPECT_LE(std::fabs(sh[b][c]), 1e-5 * sh[0][c]) << b;
    // and the reconstructed irradiance is the constant
    const auto e = irradianceCoefficients(sh);
    EXPECT_NEAR(sh9Irradiance(e, {0.3, 0.8, -0.52})[c] / v, 1.0, 1e-5);
  }
}

TEST(Sh9, RotationTurnsTheCoefficients) {
  // A map turned by 90 degrees about +Y: the l = 1 x and z coefficients swap as rotateY says (+Z toward +X).
  EquirectImage img = downsize(loadMap(dataMap("venice_sunset_512.hdr")).image, 2);
  const Sh9 a = projectSh9(runtime(), img);
  img.yaw_deg = 90;
  const Sh9 b = projectSh9(runtime(), img);
  for (int c = 0; c < 3; ++c) {
    // rotateY(d, 90): (x, y, z) -> (z, y, -x), so L1x' = L1z and L1z' = -L1x.
    EXPECT_NEAR(b[3][c], a[2][c], 1e-4 * a[0][c]);
    EXPECT_NEAR(b[2][c], -a[3][c], 1e-4 * a[0][c]);
    EXPECT_NEAR(b[1][c], a[1][c], 1e-4 * a[0][c]);
  }
}
