// host/io/map_loader.cpp: formats, sanitising and the OpenEXR envmap convention.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <limits>

#include "io/map_loader.h"
#include "core/map_stats.h"
#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {
std::string writeFloatExr(const std::string& name, int w, int h, const std::vector<float>& rgb) {
  const std::string path = (fs::temp_directory_path() / name).string();
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  out->open(path, spec);
  out->write_image(OIIO::TypeDesc::FLOAT, rgb.data());
  out->close();
  return path;
}
}  // namespace

TEST(MapLoader, SanitisesAndCountsEveryKind) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<float> rgb(8 * 4 * 3, 1.0f);
  rgb[0] = nan;       // texel 0
  rgb[3 + 1] = inf;   // texel 1
  rgb[6 + 2] = -inf;  // texel 2
  rgb[9] = -0.5f;     // texel 3
  rgb[12] = 42.0f;    // texel 4: the largest finite value
  const LoadedMap m = loadMap(writeFloatExr("envbake_bad_texels.exr", 8, 4, rgb));
  EXPECT_EQ(m.counts.nan_texels, 1u);
  EXPECT_EQ(m.counts.posinf_texels, 1u);
  EXPECT_EQ(m.counts.neginf_texels, 1u);
  EXPECT_EQ(m.counts.negative_texels, 1u);
  EXPECT_EQ(m.counts.nonfinite(), 3u);
  EXPECT_EQ(m.image.rgb[0], 0.0f);
  EXPECT_EQ(m.image.rgb[4], 42.0f);
  EXPECT_EQ(m.image.rgb[8], 0.0f);
  EXPECT_EQ(m.image.rgb[9], 0.0f);
  EXPECT_EQ(m.warnings.size(), 4u);
  for (float v : m.image.rgb) EXPECT_TRUE(std::isfinite(v) && v >= 0);
}

TEST(MapLoader, ReadsRadianceAndTiledHalfExrWithEnvmap) {
  const LoadedMap hdr = loadMap(test::dataMap("st_fagans_interior_512.hdr"));
  EXPECT_EQ(hdr.image.width, 512);
  EXPECT_EQ(hdr.image.height, 256);
  EXPECT_EQ(hdr.image.yaw_deg, 0.0);
  const LoadedMap exr = loadMap(test::dataMap("KernerEnvLatLong_512.exr"));  // half, tiled, mip-mapped, RGBA
  EXPECT_EQ(exr.image.width, 512);
  EXPECT_EQ(exr.channels, 4);
  EXPECT_EQ(exr.envmap, ExrEnvmap::Latlong);
  EXPECT_EQ(exr.image.yaw_deg, -90.0);  // OpenEXR latlong: +Z at the centre column
  const MapStats s = computeStats(exr.image);
  EXPECT_NEAR(s.max_luminance, 1331, 1.0);
  EXPECT_NEAR(s.dynamic_range_log10, 5.43, 0.01);
}

TEST(MapLoader, ReadsTheFullSizeOriginals) {
  ENVBAKE_FULL_SIZE_MAP(fagans, "st_fagans_interior_1k.hdr");  // its header repeats #?RADIANCE
  ENVBAKE_FULL_SIZE_MAP(kerner, "KernerEnvLatLong.exr");
  const LoadedMap hdr = loadMap(fagans);
  EXPECT_EQ(hdr.image.width, 1024);
  EXPECT_EQ(hdr.image.height, 512);
  const LoadedMap exr = loadMap(kerner);
  EXPECT_EQ(exr.image.width, 1024);
  EXPECT_EQ(exr.envmap, ExrEnvmap::Latlong);
  EXPECT_EQ(exr.image.yaw_deg, -90.0);
  const MapStats s = computeStats(exr.image);
  EXPECT_NEAR(s.max_luminance, 1678, 1.0);
  EXPECT_NEAR(s.dynamic_range_log10, 5.58, 0.01);
}

TEST(MapLoader, StatsOfTheSunMap) {
  const MapStats s = computeStats(loadMap(test::dataMap("pedestrian_overpass_512.hdr")).image);
  EXPECT_NEAR(s.max_luminance, 23506, 1.0);
  EXPECT_NEAR(s.dynamic_range_log10, 6.62, 0.01);
}

TEST(MapLoader, FullSizeSunExceedsTheHalfMaximum) {
  ENVBAKE_FULL_SIZE_MAP(path, "pedestrian_overpass_1k.hdr");
  const MapStats s = computeStats(loadMap(path).image);
  EXPECT_GT(s.max_luminance, 65504);  // the sun exceeds the half maximum
  EXPECT_NEAR(s.dynamic_range_log10, 7.26, 0.01);
}

TEST(MapLoader, ErrorsNameTheFile) {
  const std::string missing = (fs::temp_directory_path() / "envbake_no_such_map.hdr").string();
  try {
    loadMap(missing);
    FAIL();
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  // A size that fits no layout says which ones exist.
  const std::string odd = (fs::temp_directory_path() / "envbake_odd_size.exr").string();
  {
    std::vector<float> px(100 * 77 * 3, 1.0f);
    auto out = OIIO::ImageOutput::create(odd);
    OIIO::ImageSpec spec(100, 77, 3, OIIO::TypeDesc::FLOAT);
    ASSERT_TRUE(out->open(odd, spec));
    out->write_image(OIIO::TypeDesc::FLOAT, px.data());
    out->close();
  }
  try {
    loadMap(odd);
    FAIL();
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find(odd), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cross"), std::string::npos) << e.what();
  }
  // StageEnvCube_64.exr (OpenEXR envmap=cube, 64 x 384) is read as a strip of 64^2 faces.
  const LoadedMap stage = loadMap(test::dataMap("StageEnvCube_64.exr"));
  EXPECT_EQ(stage.layout, InputLayout::Strip);
  EXPECT_EQ(stage.cube_face_size, 64);
  EXPECT_EQ(stage.envmap, ExrEnvmap::Cube);
}

TEST(MapLoader, GuessesLayouts) {
  const ExrEnvmap none = ExrEnvmap::None;
  EXPECT_EQ(guessLayout(1000, 500, none), InputLayout::Equirect);
  EXPECT_EQ(guessLayout(400, 300, none), InputLayout::Cross);
  EXPECT_EQ(guessLayout(300, 400, none), InputLayout::Cross);
  EXPECT_EQ(guessLayout(256, 1536, none), InputLayout::Strip);
  EXPECT_EQ(guessLayout(256, 1536, ExrEnvmap::Cube), InputLayout::Strip);
  EXPECT_EQ(guessLayout(100, 77, none), std::nullopt);
  EXPECT_STREQ(layoutGuessName(guessLayout(100, 77, none)), "unknown");
}
