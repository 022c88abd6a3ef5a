// Every output format and layout through a real bake (host/io/cube_writer.cpp): files listed with what decodes them,
// the EXR cube file's envmap attribute and orientation, RGBM/RGBD decoded with the manifest's own formula, RGBE,
// and a half EXR of the sun map without Inf.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/conventions.h"
#include "io/map_loader.h"
#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

fs::path scratch(const std::string& name) { return envbake::test::scratchFolder("outputs_" + name); }

std::vector<float> readFloat(const fs::path& p, int channels, int* w = nullptr, int* h = nullptr) {
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p;
  if (!in) return {};
  const OIIO::ImageSpec& s = in->spec();
  if (w) *w = s.width;
  if (h) *h = s.height;
  std::vector<float> v(size_t(s.width) * s.height * channels);
  in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, v.data());
  return v;
}

std::vector<unsigned char> readBytes(const fs::path& p) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(p.string(), &config);
  EXPECT_TRUE(in) << p;
  std::vector<unsigned char> v(size_t(in->spec().width) * in->spec().height * 4);
  in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, v.data());
  return v;
}

}  // namespace

TEST(OutputFormats, EveryFormatAndLayoutDecodesToTheFloatFaces) {
  const fs::path d = scratch("all");
  std::ofstream(d / "job.yaml")
      << "output_dir: .\njobs:\n  - name: o\n    input: " ENVBAKE_SOURCE_DIR "/tests/data/potsdamer_platz_512.hdr\n"
         "    cube_size: 16\n    specular: {levels: 2}\n    dfg: false\n    formats:\n"
         "      - {format: exr, pixel: float}\n"
         "      - {format: exr, pixel: float, layout: strip}\n"
         "      - {format: exr, pixel: half, layout: equirect}\n"
         "      - {format: png, preset: karis}\n"
         "      - {format: hdr}\n";
  const std::string cmd = std::string(ENVBAKE_EXE) + " bake -q " + (d / "job.yaml").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const json m = json::parse(std::ifstream(d / "o" / "manifest.json"));
  std::map<std::string, json> byPath;
  for (const json& f : m["files"]) byPath[f["path"]] = f;
  // Level 1's float faces are the truth the other encodings are checked against.
  const char* faces[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  std::vector<std::vector<float>> face(6);
  for (int f = 0; f < 6; ++f) {
    ASSERT_TRUE(byPath.count(std::string("specular/m1_") + faces[f] + ".exr"));
    face[f] = readFloat(d / "o" / "specular" / (std::string("m1_") + faces[f] + ".exr"), 3);
  }
  // The strip: an OpenEXR cube map our loader reads back to the same faces, exactly.
  const json& strip = byPath.at("specular/m1_cube.exr");
  EXPECT_EQ(strip["height"], 6 * 8);
  const LoadedMap back = loadMap((d / "o" / "specular" / "m1_cube.exr").string());
  EXPECT_EQ(back.envmap, ExrEnvmap::Cube);
  ASSERT_EQ(back.cube.size, 8);
  double worst = 0;
  for (int f = 0; f < 6; ++f)
    for (size_t t = 0; t < face[f].size(); ++t) worst = std::max(worst, double(std::fabs(back.cube.at(f, 0, 0)[t] - face[f][t])));
  EXPECT_EQ(worst, 0.0);
  // The equirect: 4N x 2N.
  EXPECT_EQ(byPath.at("specular/m1_equirect.exr")["width"], 32);
  EXPECT_EQ(byPath.at("irradiance/equirect.exr")["height"], 64);
  // PNG RGBM: decoded with the manifest's range and gamma, by the formula it states.
  for (int f = 0; f < 6; ++f) {
    const json& e = byPath.at(std::string("specular/m1_") + faces[f] + ".png");
    EXPECT_EQ(e["encoding"], "rgbm");
    EXPECT_NE(e["decode"].get<std::string>().find("C.a"), std::string::npos);
    const double range = e["range"], gamma = e["gamma"];
    const std::vector<unsigned char> px = readBytes(d / "o" / "specular" / (std::string("m1_") + faces[f] + ".png"));
    double worstRel = 0;
    for (size_t t = 0; t < px.size() / 4; ++t) {
      double top = 0;
      for (int c = 0; c < 3; ++c) top = std::max(top, double(face[f][3 * t + c]));
      for (int c = 0; c < 3; ++c) {
        const double dec = std::pow(px[4 * t + c] / 255.0 * (px[4 * t + 3] / 255.0) * range, gamma);
        if (top > 0.05) worstRel = std::max(worstRel, std::fabs(dec - face[f][3 * t + c]) / top);
      }
    }
    EXPECT_LE(worstRel, 0.009) << faces[f];
    if (f == 0) std::printf("[ measured ] RGBM karis through a bake, +X level 1: worst %.3f%% of the texel's top\n", 100 * worstRel);
  }
  // Radiance HDR within RGBE's precision.
  const std::vector<float> hdr = readFloat(d / "o" / "specular" / "m1_px.hdr", 3);
  double worstHdr = 0;
  for (size_t t = 0; t < hdr.size() / 3; ++t) {
    double top = 0;
    for (int c = 0; c < 3; ++c) top = std::max(top, double(face[0][3 * t + c]));
    for (int c = 0; c < 3; ++c) if (top > 0) worstHdr = std::max(worstHdr, std::fabs(hdr[3 * t + c] - face[0][3 * t + c]) / top);
  }
  EXPECT_LE(worstHdr, 0.008);
  fs::remove_all(d);
}

TEST(OutputFormats, HalfExrOfTheSunMapHoldsNoInfAndRgbmClipsAreReported) {
  const fs::path d = scratch("sun");
  std::ofstream(d / "job.yaml")
      << "output_dir: .\njobs:\n  - name: s\n    input: " ENVBAKE_SOURCE_DIR "/tests/data/pedestrian_overpass_512.hdr\n"
         "    cube_size: 64\n    specular: {levels: 2}\n    irradiance: false\n    dfg: false\n    formats:\n"
         "      - {format: exr, pixel: half}\n      - {format: png, preset: three}\n";
  const std::string cmd = std::string(ENVBAKE_EXE) + " bake -q " + (d / "job.yaml").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const json m = json::parse(std::ifstream(d / "s" / "manifest.json"));
  size_t clipped = 0, exrFiles = 0;
  for (const json& f : m["files"]) {
    if (f["format"] == "exr") {
      ++exrFiles;
      for (float v : readFloat(d / "s" / f["path"].get<std::string>(), 3)) ASSERT_TRUE(std::isfinite(v)) << f["path"];
    }
    if (f["format"] == "png" && f["product"] != "preview") clipped += f["clipped_texels"].get<size_t>();
  }
  EXPECT_EQ(exrFiles, 12u);
  EXPECT_GT(clipped, 0u);  // the sun is far above three.js's range 7
  bool warned = false;
  for (const json& w : m["warnings"]) warned |= w.get<std::string>().find("of the energy lost") != std::string::npos;
  EXPECT_TRUE(warned);
  fs::remove_all(d);
}
