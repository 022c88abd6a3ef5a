// Level 0 on the device (kernels/resample.cl) against the brute-force CPU reference (host/reference/resample.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/conventions.h"
#include "io/map_loader.h"
#include "core/map_stats.h"
#include "stages/procedural.h"
#include "reference/resample.h"
#include "stages/bright_texels.h"
#include "stages/resample.h"
#include "stages/specular_plan.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

namespace {

struct Measured {
  ErrorStats err;
  double energy_ratio_device;     // device cube energy / source energy
  double energy_ratio_reference;  // reference cube energy / source energy
  double max_area_error;          // reference's own splitting: max |area credited / omega - 1|
};

Measured measure(const EquirectImage& img, int n, const char* label) {
  const MapStats st = computeStats(img);
  ResampleInfo info;
  const CubeMap dev = resampleToCube(runtime(), img, n, &info);
  const reference::ReferenceCube ref = reference::resampleEquirectToCube(img, n, 6);
  Measured m;
  m.err = compareLuminance(dev.rgb, ref.rgb, 0.01);
  m.energy_ratio_device = cubeEnergy(dev) / st.energy;
  double e = 0, areaErr = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const size_t t = (size_t(f) * n + j) * n + i;
        const double omega = cubeTexelSolidAngle(i, j, n);
        e += luminance(ref.rgb[3 * t], ref.rgb[3 * t + 1], ref.rgb[3 * t + 2]) * omega;
        areaErr = std::max(areaErr, std::fabs(ref.area[t] / omega - 1.0));
      }
  m.energy_ratio_reference = e / st.energy;
  m.max_area_error = areaErr;
  std::printf("[ measured ] %s %dx%d -> %d: relRMSE %.3g, max rel err %.3g, energy dev %+.2e ref %+.2e, "
              "ref area err %.2e, device area err %.2e, refine %d, kernel %.0f ms\n",
              label, img.width, img.height, n, m.err.rel_rmse, m.err.max_rel_error, m.energy_ratio_device - 1,
              m.energy_ratio_reference - 1, m.max_area_error, info.max_solid_angle_error, info.refine, info.kernel_ms);
  {
    const size_t t = m.err.worst;
    std::printf("   worst texel %zu (face %zu, %zu, %zu): dev Y %.6g ref Y %.6g mean %.6g\n", t, t / (n * n),
                t % n, (t / n) % n, luminance(dev.rgb[3 * t], dev.rgb[3 * t + 1], dev.rgb[3 * t + 2]),
                luminance(ref.rgb[3 * t], ref.rgb[3 * t + 1], ref.rgb[3 * t + 2]), st.mean_luminance);
  }
  return m;
}

ProceduralSpec sunSky(double diameterDeg, float radiance) {
  ProceduralSpec s;
  s.kind = ProceduralKind::Sky;
  s.width = 256;
  s.sun_diameter_deg = diameterDeg;
  s.sun_radiance = {radiance, radiance, radiance};
  s.sun_elevation_deg = 41;
  s.sun_azimuth_deg = 23;
  return s;
}

}  // namespace

TEST(Resample, RealMapDownsizedMatchesReference) {
  LoadedMap m = loadMap(dataMap("pedestrian_overpass_512.hdr"));
  const EquirectImage small = downsize(m.image, 4);  // 128 x 64, sun kept
  const Measured r = measure(small, 32, "pedestrian_overpass 128x64");
  EXPECT_LT(r.max_area_error, 5e-3);  // the reference itself (depth 6; bright texels deeper)
  EXPECT_LT(r.err.rel_rmse, 0.01);
  EXPECT_LT(r.err.max_rel_error, 0.01);
  EXPECT_NEAR(r.energy_ratio_device, 1.0, 1e-4);
  EXPECT_NEAR(r.energy_ratio_reference, 1.0, 1e-9);
}

TEST(Resample, RealMapInteriorMatchesReference) {
  LoadedMap m = loadMap(dataMap("st_fagans_interior_512.hdr"));
  const Measured r = measure(downsize(m.image, 4), 16, "st_fagans_interior 128x64");
  EXPECT_LT(r.err.rel_rmse, 0.005);
  EXPECT_LT(r.err.max_rel_error, 0.01);
  EXPECT_NEAR(r.energy_ratio_device, 1.0, 1e-3);
}

TEST(Resample, ProceduralSunMatchesReference) {
  EquirectImage img = generateProcedural(runtime(), sunSky(2.0, 1e5f));
  const Measured r = measure(img, 32, "sky sun 2deg 1e5");
  EXPECT_LT(r.err.rel_rmse, 0.01);
  EXPECT_LT(r.err.max_rel_error, 0.02);
  EXPECT_NEAR(r.energy_ratio_device, 1.0, 1e-3);
}

TEST(Resample, SunSmallerThanATexelIsNeitherLostNorDuplicated) {
  // A 0.1 degree sun in a 256 x 128 map (texel 1.4 degrees) resampled to 8 and to 128 per face.
  EquirectImage img = generateProcedural(runtime(), sunSky(0.1, 1e6f));
  for (int n : {8, 64}) {
    const Measured r = measure(img, n, "sky sun 0.1deg 1e6");
    EXPECT_NEAR(r.energy_ratio_device, 1.0, 1e-3) << n;
    EXPECT_LT(r.err.rel_rmse, 0.01) << n;
  }
}

TEST(Resample, RotationMatchesReference) {
  LoadedMap m = loadMap(dataMap("venice_sunset_512.hdr"));
  EquirectImage small = downsize(m.image, 4);
  small.yaw_deg = 37.0;
  const Measured r = measure(small, 16, "venice_sunset 128x64 yaw 37");
  EXPECT_LT(r.err.rel_rmse, 0.01);
  EXPECT_NEAR(r.energy_ratio_device, 1.0, 1e-3);
}

TEST(Resample, FurnaceIsExact) {
  const Rgb value{1.5f, 0.25f, 3.0f};
  const EquirectImage img = constantMap(64, value);
  for (int n : {1, 2, 7, 16, 256}) {
    const CubeMap cube = resampleToCube(runtime(), img, n);
    double worst = 0;
    for (size_t t = 0; t < cube.rgb.size(); t += 3)
      for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::fabs(cube.rgb[t + ch] / value[ch] - 1.0));
    EXPECT_LT(worst, 1e-5) << "face size " << n;
  }
}

TEST(Resample, EnergyKeptOnEveryRealEquirectMap) {
  for (const std::string& name : equirectMaps()) {
    LoadedMap m = loadMap(dataMap(name));
    const MapStats st = computeStats(m.image);
    for (int n : {64, 256}) {
      const CubeMap cube = resampleToCube(runtime(), m.image, n);
      const double ratio = cubeEnergy(cube) / st.energy;
      std::printf("[ measured ] %s -> %d: energy %+.2e\n", name.c_str(), n, ratio - 1);
      EXPECT_NEAR(ratio, 1.0, 1e-4) << name << " at " << n;
    }
  }
}

TEST(Resample, OneBrightTexelAtThePoleOnAFaceEdgeAndAtACubeCorner) {
  // Directions where the mappings are singular or texels meet: the pole (centre of +Y), the +X/+Z edge, the
  // (1, 1, 1) corner, the equirect seam (-X).
  const std::pair<double, double> where[] = {{90, 0}, {0, 45}, {35.26439, 45}, {0, 180}, {-90, 0}};
  for (auto [elevation, azimuth] : where) {
    ProceduralSpec s;
    s.kind = ProceduralKind::Point;
    s.width = 512;
    s.value = {1e6f, 1e6f, 1e6f};
    s.background = {0.1f, 0.1f, 0.1f};
    s.elevation_deg = elevation;
    s.azimuth_deg = azimuth;
    const EquirectImage img = generateProcedural(runtime(), s);
    const double energy = computeStats(img).energy;
    for (int n : {2, 64, 256}) {
      ResampleInfo info;
      const CubeMap cube = resampleToCube(runtime(), img, n, &info);
      const double ratio = cubeEnergy(cube) / energy;
      EXPECT_NEAR(ratio, 1.0, 1e-4) << "elevation " << elevation << " azimuth " << azimuth << " face size " << n;
      // Dim texels are cut into cells at most ~2.5 corner texels wide, whose parallel sides are chords: the
      // texel areas so measured are within 4.5e-4 of exact here (values divide by the measured area).
      EXPECT_LT(info.max_solid_angle_error, 1e-3) << n;
      for (float v : cube.rgb) ASSERT_TRUE(std::isfinite(v) && v >= 0);
    }
  }
}

namespace {

// The largest difference between two cubes relative to max(|b|, floor) texel by texel, floor a thousandth of b's
// mean.
double worstRelativeDifference(const CubeMap& a, const CubeMap& b) {
  double mean = 0;
  for (float v : b.rgb) mean += std::fabs(v);
  const double floor = 1e-3 * mean / double(b.rgb.size());
  double worst = 0;
  for (size_t t = 0; t < a.rgb.size(); ++t)
    worst = std::max(worst, std::fabs(double(a.rgb[t]) - b.rgb[t]) / std::max(std::fabs(double(b.rgb[t])), floor));
  return worst;
}

}  // namespace

TEST(Resample, TheSymmetricKernelEqualsClippingEveryTexel) {
  // One texel's clipped areas serve its 16 or 8 images (kernels/resample.cl): the cubes must be those of clipping
  // every texel on its own, to rounding, for the value and for the remainder (the bright split's keep), with
  // bright texels (the fine cells) among the images, and for an EXR lat-long (a quarter turn: its columns shift).
  ProceduralSpec point;
  point.kind = ProceduralKind::Point;
  point.width = 512;
  point.value = {1e6f, 1e6f, 1e6f};
  point.background = {0.1f, 0.1f, 0.1f};
  point.elevation_deg = 35.26439;
  point.azimuth_deg = 45;
  std::vector<std::pair<std::string, EquirectImage>> maps = {{"point", generateProcedural(runtime(), point)},
                                                              {"sun sky", generateProcedural(runtime(), sunSky(2, 5e4f))}};
  for (const std::string& name : {std::string("st_fagans_interior_512.hdr"), std::string("KernerEnvLatLong_512.exr")})
    maps.push_back({name, loadMap(dataMap(name)).image});
  for (const auto& [name, img] : maps) {
    const std::vector<float> keep = splitBrightTexels(img, brightThresholdOverMean(), maxBrightTexels()).keep;
    for (int n : {2, 6, 64, 256}) {
      ResampleInfo used, ignored;
      CubeMap remUsed, remIgnored;
      const CubeMap a = resampleToCube(runtime(), img, n, keep, remUsed, &used, FootprintSymmetry::Use);
      const CubeMap b = resampleToCube(runtime(), img, n, keep, remIgnored, &ignored, FootprintSymmetry::Ignore);
      ASSERT_TRUE(used.symmetric && !ignored.symmetric) << name;
      const double value = worstRelativeDifference(a, b), remainder = worstRelativeDifference(remUsed, remIgnored);
      std::printf("[ measured ] %s -> %d: symmetric against every texel clipped: value %.2e, remainder %.2e, "
                  "solid angle %.2e against %.2e; %.0f ms against %.0f ms\n",
                  name.c_str(), n, value, remainder, used.max_solid_angle_error, ignored.max_solid_angle_error,
                  used.kernel_ms, ignored.kernel_ms);
      EXPECT_LT(value, 2e-5) << name << " at " << n;
      EXPECT_LT(remainder, 2e-5) << name << " at " << n;
      EXPECT_NEAR(used.max_solid_angle_error, ignored.max_solid_angle_error, 1e-5) << name << " at " << n;
    }
  }
}

TEST(Resample, ARotatedOrOddSizedSourceClipsEveryTexel) {
  EquirectImage img = constantMap(64, {1.0f, 1.0f, 1.0f});
  ResampleInfo info;
  resampleToCube(runtime(), img, 16, &info);
  EXPECT_TRUE(info.symmetric);
  resampleToCube(runtime(), img, 7, &info);
  EXPECT_FALSE(info.symmetric) << "odd face size";
  img.yaw_deg = -90;  // an OpenEXR lat-long: a whole number of columns
  resampleToCube(runtime(), img, 16, &info);
  EXPECT_TRUE(info.symmetric) << "a quarter turn";
  img.yaw_deg = 10;
  resampleToCube(runtime(), img, 16, &info);
  EXPECT_FALSE(info.symmetric) << "rotated source";
}
