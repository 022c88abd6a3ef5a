// Every input layout against the equirect it was made from, OpenEXR's latlong and cube conventions against each
// other, and bad files of every format (host/io/map_loader.cpp, host/io/cube_layouts.cpp).
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfEnvmap.h>
#include <ImfEnvmapAttribute.h>
#include <ImfStandardAttributes.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "io/cube_layouts.h"
#include "io/map_loader.h"
#include "reference/resample.h"
#include "stages/resample.h"
#include "stages/specular.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return envbake::test::scratchFolder("layouts_" + name); }

void writeFloatExr(const std::string& path, int w, int h, const float* rgb) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  ASSERT_TRUE(out->open(path, spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, rgb));
  out->close();
}

CubeMap toCube(const reference::ReferenceCube& r) {
  CubeMap c(r.size);
  for (size_t t = 0; t < c.rgb.size(); ++t) c.rgb[t] = float(r.rgb[t]);
  return c;
}

// Level 0 of the chain from a loaded map, as a bake makes it (the native cube when the map came as one).
CubeMap level0(const LoadedMap& m, int n) {
  SpecularSettings s;
  s.levels = 1;
  return bakeSpecularChain(runtime(), m.image, n, s, m.cube.size > 0 ? &m.cube : nullptr).levels[0].cube;
}

double relRmse(const CubeMap& a, const CubeMap& b) {
  std::vector<double> ref(b.rgb.begin(), b.rgb.end());
  return compareLuminance(a.rgb, ref, 0.01).rel_rmse;
}

}  // namespace

// The cube a layout holds is made from an equirect by the CPU reference, written in that layout, read back, and
// baked to level 0 at the face size: it must match the level 0 baked from the equirect itself. A face put in the
// wrong place or turned would be tens of percent off; the measured error is the cost of reading cube inputs
// through an equirect four times the face size wide.
TEST(InputLayouts, EveryLayoutMatchesTheEquirectItWasMadeFrom) {
  const EquirectImage src = downsize(loadMap(dataMap("venice_sunset_512.hdr")).image, 2);  // 256x128
  const int n = 32;
  const CubeMap made = toCube(reference::resampleEquirectToCube(src, n, 6));
  const CubeMap direct = resampleToCube(runtime(), src, n);
  const fs::path d = scratch("layouts");
  for (CubeLayout layout : {CubeLayout::HorizontalCross, CubeLayout::VerticalCross, CubeLayout::VerticalStrip,
                            CubeLayout::HorizontalStrip}) {
    int w = 0, h = 0;
    const std::vector<float> img = layoutFromCube(made, layout, &w, &h);
    const std::string path = (d / (cubeLayoutName(layout) + ".exr")).string();
    writeFloatExr(path, w, h, img.data());
    const LoadedMap m = loadMap(path);
    EXPECT_EQ(m.cube_face_size, n) << path;
    const CubeMap back = level0(m, n);
    const double e = relRmse(back, direct), self = relRmse(made, direct);
    std::printf("[ measured ] layout %s (%dx%d, read as %s): level 0 relRMSE %.3f%% against the equirect's "
                "(the reference cube itself: %.3f%%)\n",
                cubeLayoutName(layout).c_str(), w, h, envbake::name(m.layout), 100 * e, 100 * self);
    EXPECT_LE(e, 0.003) << cubeLayoutName(layout);
  }
  // Six files by a {face} pattern, in posx/negx naming.
  const char* names[6] = {"posx", "negx", "posy", "negy", "posz", "negz"};
  for (int f = 0; f < 6; ++f)
    writeFloatExr((d / (std::string("sky_") + names[f] + ".exr")).string(), n, n, made.at(f, 0, 0));
  const LoadedMap m = loadMap((d / "sky_{face}.exr").string());
  EXPECT_EQ(m.layout, InputLayout::Faces);
  const double e = relRmse(level0(m, n), direct);
  std::printf("[ measured ] layout faces (posx...negz): level 0 relRMSE %.3f%%\n", 100 * e);
  // Through the equirect the pipeline would otherwise use (four times the face size wide): what native reading saves.
  const double viaEquirect = relRmse(resampleToCube(runtime(), m.image, n), direct);
  std::printf("[ measured ] the same cube read through its 128x64 equirect instead: %.1f%%\n", 100 * viaEquirect);
  EXPECT_LE(e, 0.003);
  // The test can tell a wrong face: swapping +X and -X in the cross is far off.
  CubeMap swapped = made;
  std::swap_ranges(swapped.at(0, 0, 0), swapped.at(1, 0, 0), swapped.at(1, 0, 0));
  int w = 0, h = 0;
  const std::vector<float> bad = layoutFromCube(swapped, CubeLayout::HorizontalCross, &w, &h);
  writeFloatExr((d / "bad.exr").string(), w, h, bad.data());
  const double eb = relRmse(level0(loadMap((d / "bad.exr").string()), n), direct);
  std::printf("[ measured ] the same cross with +X and -X swapped: %.1f%%\n", 100 * eb);
  EXPECT_GE(eb, 0.1);
  fs::remove_all(d);
}

// A lat-long file and a cube file of the same scene, both in OpenEXR's own conventions (ImfEnvmap), bake to the
// same cube. The cube file is made with OpenEXR's functions: each pixel of each face looks along
// Imf::CubeMap::direction and takes the lat-long texel at Imf::LatLongMap::pixelPosition of that direction.
TEST(InputLayouts, OpenExrLatLongAndCubeFilesOfOneSceneBakeAlike) {
  const std::string latlong = dataMap("KernerEnvLatLong_512.exr");
  auto in = OIIO::ImageInput::open(latlong);
  ASSERT_TRUE(in);
  const int lw = in->spec().width, lh = in->spec().height;
  std::vector<float> ll(size_t(lw) * lh * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, ll.data()));
  in->close();
  const int sof = 128;
  const Imath::Box2i dw(Imath::V2i(0, 0), Imath::V2i(sof - 1, 6 * sof - 1));
  const Imath::Box2i lldw(Imath::V2i(0, 0), Imath::V2i(lw - 1, lh - 1));
  std::vector<float> cube(size_t(sof) * 6 * sof * 3);
  for (int face = 0; face < 6; ++face)
    for (int y = 0; y < sof; ++y)
      for (int x = 0; x < sof; ++x) {
        const Imf::CubeMapFace f = Imf::CubeMapFace(face);
        // 8 x 8 directions across the pixel, each taking the lat-long texel it falls in.
        double acc[3] = {0, 0, 0};
        for (int sy = 0; sy < 8; ++sy)
          for (int sx = 0; sx < 8; ++sx) {
            const Imath::V2f sub(x - 0.5f + (sx + 0.5f) / 8, y - 0.5f + (sy + 0.5f) / 8);
            const Imath::V3f dir = Imf::CubeMap::direction(f, dw, sub);
            const Imath::V2f p = Imf::LatLongMap::pixelPosition(lldw, dir);
            const int px = std::clamp(int(std::lround(p.x)), 0, lw - 1);
            const int py = std::clamp(int(std::lround(p.y)), 0, lh - 1);
            for (int c = 0; c < 3; ++c) acc[c] += ll[(size_t(py) * lw + px) * 3 + c] / 64.0;
          }
        const Imath::V2f pix = Imf::CubeMap::pixelPosition(f, dw, Imath::V2f(x, y));
        const size_t at = (size_t(std::lround(pix.y)) * sof + size_t(std::lround(pix.x))) * 3;
        for (int c = 0; c < 3; ++c) cube[at + c] = float(acc[c]);
      }
  const fs::path d = scratch("exrpair");
  const std::string cubePath = (d / "kerner_cube.exr").string();
  {
    Imf::Header header(sof, 6 * sof);
    Imf::addEnvmap(header, Imf::ENVMAP_CUBE);
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c)
      fb.insert(c == 0 ? "R" : c == 1 ? "G" : "B",
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(cube.data() + c), 3 * sizeof(float),
                           3 * sizeof(float) * sof));
    Imf::OutputFile file(cubePath.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(6 * sof);
  }
  const LoadedMap a = loadMap(latlong), b = loadMap(cubePath);
  EXPECT_EQ(b.envmap, ExrEnvmap::Cube);
  const int n = 32;
  const CubeMap ca = level0(a, n), cb = level0(b, n);
  // The sun's few texels dominate a plain relRMSE, and the cube file made here by point sampling the lat-long (and
  // OpenEXR's pixel centres on the face edges) moves some of its energy to a neighbour; so compare with every channel
  // clamped at 20 x the mean as well, and check the sun's energy with a rough level.
  auto clamped = [](CubeMap c, double cap) {
    for (float& v : c.rgb) v = std::min(v, float(cap));
    return c;
  };
  double mean = 0;
  for (float v : ca.rgb) mean += v;
  mean /= ca.rgb.size();
  const double e = relRmse(cb, ca), ec = relRmse(clamped(cb, 20 * mean), clamped(ca, 20 * mean));
  SpecularSettings rough;
  rough.levels = 3;
  rough.min_face_size = 1;
  const CubeMap ra = bakeSpecularChain(runtime(), a.image, n, rough, nullptr).levels[1].cube;
  const CubeMap rb = bakeSpecularChain(runtime(), b.image, n, rough, &b.cube).levels[1].cube;
  const double er = relRmse(rb, ra);
  std::printf("[ measured ] KernerEnvLatLong: OpenEXR cube file (made with ImfEnvmap) against the latlong file at %d: "
              "level 0 relRMSE %.1f%% (%.2f%% with channels clamped at 20 x the mean), roughness 0.5: %.2f%%; energy "
              "%+.2f%%\n",
              n, 100 * e, 100 * ec, 100 * er, 100 * (cubeEnergy(cb) / cubeEnergy(ca) - 1));
  EXPECT_LE(ec, 0.10);  // measured 6.7%: OpenEXR pixel centres lie on the face edges, ours half a texel in
  EXPECT_LE(er, 0.05);
  // Turned the other ways it is far off: the lat-long yaw and the cube's face orientation agree only one way.
  for (double yaw : {0.0, 90.0, 180.0}) {
    LoadedMap a2 = a;
    a2.image.yaw_deg = yaw;
    EXPECT_GE(relRmse(clamped(cb, 20 * mean), clamped(level0(a2, n), 20 * mean)), 5 * ec) << yaw;
  }
  fs::remove_all(d);
}

TEST(InputLayouts, NonPowerOfTwoEquirectLdrAndScale) {
  const fs::path d = scratch("npot");
  // 1000x500 float TIFF, point-sampled from a 512x256 map.
  const EquirectImage src = loadMap(dataMap("potsdamer_platz_512.hdr")).image;
  std::vector<float> img(size_t(1000) * 500 * 3);
  for (int j = 0; j < 500; ++j)
    for (int i = 0; i < 1000; ++i)
      for (int c = 0; c < 3; ++c)
        img[(size_t(j) * 1000 + i) * 3 + c] = src.at(i * src.width / 1000, j * src.height / 500)[c];
  {
    auto out = OIIO::ImageOutput::create("tif");
    OIIO::ImageSpec spec(1000, 500, 3, OIIO::TypeDesc::FLOAT);
    ASSERT_TRUE(out->open((d / "npot.tif").string(), spec));
    out->write_image(OIIO::TypeDesc::FLOAT, img.data());
    out->close();
  }
  const LoadedMap m = loadMap((d / "npot.tif").string());
  EXPECT_EQ(m.image.width, 1000);
  const CubeMap c = resampleToCube(runtime(), m.image, 64);
  for (float v : c.rgb) ASSERT_TRUE(std::isfinite(v) && v >= 0);
  // An 8-bit PNG: sRGB-decoded, then scaled.
  std::vector<unsigned char> ldr(size_t(64) * 32 * 3, 188);  // sRGB 188/255 = linear 0.5029...
  {
    auto out = OIIO::ImageOutput::create("png");
    OIIO::ImageSpec spec(64, 32, 3, OIIO::TypeDesc::UINT8);
    ASSERT_TRUE(out->open((d / "ldr.png").string(), spec));
    out->write_image(OIIO::TypeDesc::UINT8, ldr.data());
    out->close();
  }
  LoadOptions o;
  o.scale = 4.0;
  const LoadedMap p = loadMap((d / "ldr.png").string(), o);
  const double lin = std::pow((188 / 255.0 + 0.055) / 1.055, 2.4);
  EXPECT_NEAR(p.image.rgb[0], 4.0 * lin, 1e-5);
  fs::remove_all(d);
}

TEST(InputLayouts, TruncatedFilesOfEveryFormatNameTheFile) {
  const fs::path d = scratch("corrupt");
  const EquirectImage src = downsize(loadMap(dataMap("venice_sunset_512.hdr")).image, 4);
  std::vector<unsigned char> ldr(src.rgb.size());
  for (size_t t = 0; t < ldr.size(); ++t) ldr[t] = (unsigned char)std::min(255.0f, src.rgb[t] * 255.0f);
  for (const char* ext : {"hdr", "exr", "tif", "png", "jpg"}) {
    const std::string path = (d / (std::string("map.") + ext)).string();
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out) << ext;
    const bool isLdr = std::string(ext) == "png" || std::string(ext) == "jpg";
    OIIO::ImageSpec spec(src.width, src.height, 3, isLdr ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    ASSERT_TRUE(out->open(path, spec));
    if (isLdr) out->write_image(OIIO::TypeDesc::UINT8, ldr.data());
    else out->write_image(OIIO::TypeDesc::FLOAT, src.rgb.data());
    out->close();
    EXPECT_NO_THROW(loadMap(path)) << ext;
    // Keep the first third of the file.
    const auto size = fs::file_size(path);
    fs::resize_file(path, size / 3);
    try {
      loadMap(path);
      ADD_FAILURE() << ext << ": a truncated file loaded";
    } catch (const MapError& e) {
      const std::string msg = e.what();
      std::printf("[ measured ] truncated .%s: %s\n", ext, msg.c_str());
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
    }
  }
  fs::remove_all(d);
}
