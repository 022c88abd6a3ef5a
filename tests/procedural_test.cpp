// kernels/procedural.cl: the sun's energy, the furnace and the single texel.
#include <gtest/gtest.h>

#include <cmath>

#include "core/conventions.h"
#include "core/map_stats.h"
#include "stages/procedural.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

namespace {
// Energy of the map minus what the sky alone would give: the sun's energy, measured.
double sunEnergy(ProceduralSpec s) {
  const double withSun = computeStats(generateProcedural(runtime(), s)).energy;
  s.sun_radiance = {0, 0, 0};
  EquirectImage sky = generateProcedural(runtime(), s);
  // (The disk replaces the sky it covers; that sky is about 1e-6 of the sun here.)
  return withSun - computeStats(sky).energy;
}
}  // namespace

TEST(Procedural, SunDiskEnergyIsRadianceTimesDiskSolidAngle) {
  for (double diameter : {0.53, 2.0, 0.3, 0.1, 0.05, 0.005}) {
    ProceduralSpec s;
    s.width = 512;
    s.sun_diameter_deg = diameter;
    s.sun_radiance = {1e6f, 1e6f, 1e6f};
    s.sun_elevation_deg = 27;
    s.sun_azimuth_deg = 71;
    const double r = 0.5 * diameter * kPi / 180.0;
    const double expected = 1e6 * 2.0 * kPi * (1.0 - std::cos(r));
    const double measured = sunEnergy(s);
    std::printf("[ measured ] sun %.3g deg in 512x256: energy ratio %.5f\n", diameter, measured / expected);
    EXPECT_NEAR(measured / expected, 1.0, 0.003) << diameter;
  }
}

TEST(Procedural, SunSitsWhereElevationAndAzimuthSay) {
  ProceduralSpec s;
  s.width = 256;
  s.sun_elevation_deg = 30;
  s.sun_azimuth_deg = 90;  // toward +Z
  s.sun_diameter_deg = 1.0;
  const EquirectImage img = generateProcedural(runtime(), s);
  size_t best = 0;
  for (size_t t = 0; t < img.texels(); ++t)
    if (img.rgb[3 * t + 1] > img.rgb[3 * best + 1]) best = t;
  const Vec3 d = equirectDirection((best % 256 + 0.5) / 256.0, (best / 256 + 0.5) / 128.0);
  EXPECT_NEAR(d.y, std::sin(30 * kPi / 180), 0.02);
  EXPECT_GT(d.z, 0.85);
}

TEST(Procedural, ConstantIsTheValueEverywhere) {
  const Rgb value{0.5f, 2.0f, 7.0f};
  const EquirectImage img = constantMap(16, value);
  for (size_t t = 0; t < img.texels(); ++t)
    for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(img.rgb[3 * t + ch], value[ch]);
}

TEST(Procedural, PointIsOneTexel) {
  ProceduralSpec s;
  s.kind = ProceduralKind::Point;
  s.width = 64;
  s.value = {1e5f, 1e5f, 1e5f};
  s.elevation_deg = 0;
  s.azimuth_deg = 0;  // +X: u = 0.5, v = 0.5
  const EquirectImage img = generateProcedural(runtime(), s);
  size_t lit = 0;
  for (size_t t = 0; t < img.texels(); ++t) lit += img.rgb[3 * t] > 0;
  EXPECT_EQ(lit, 1u);
  EXPECT_EQ(img.at(32, 16)[0], 1e5f);
}
