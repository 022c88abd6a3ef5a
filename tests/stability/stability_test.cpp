// Where methods break: one test per failure mode, each asserting what envbake guarantees there, through the whole
// bake where it matters (tests/stability/README.md lists them, with what peers do in the same case).
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../test_support.h"
#include "core/conventions.h"
#include "reference/specular.h"
#include "stages/specular.h"

using namespace envbake;
using namespace envbake::test;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

json readJson(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return json::parse(ss.str());
}

int bake(const fs::path& jobFile) {
  const int rc = std::system((std::string(ENVBAKE_EXE) + " bake -q " + jobFile.string() + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Every image file a manifest lists decodes, and every value in it is finite; returns the largest value seen.
double checkAllFinite(const fs::path& dir) {
  double largest = 0;
  const json m = readJson(dir / "manifest.json");
  for (const json& f : m["files"]) {
    const std::string fmt = f["format"];
    if (fmt != "exr" && fmt != "png" && fmt != "hdr") continue;
    auto in = OIIO::ImageInput::open((dir / f["path"].get<std::string>()).string());
    EXPECT_TRUE(in) << f["path"];
    if (!in) continue;
    const auto& s = in->spec();
    std::vector<float> px(size_t(s.width) * s.height * s.nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, px.data()));
    for (float v : px) {
      EXPECT_TRUE(std::isfinite(v)) << f["path"];
      if (!std::isfinite(v)) break;
      largest = std::max(largest, double(v));
    }
  }
  return largest;
}

void writeExr(const fs::path& p, int w, int h, const std::vector<float>& rgb) {
  auto out = OIIO::ImageOutput::create(p.string());
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  ASSERT_TRUE(out->open(p.string(), spec));
  out->write_image(OIIO::TypeDesc::FLOAT, rgb.data());
  out->close();
}

}  // namespace

// A sun 10^2 ... 10^6 times the sky: every specular level still within the bounds of the reference.
TEST(Stability, SunFrom1e2To1e6TimesTheSky) {
  for (double contrast : {1e2, 1e4, 1e6}) {
    ProceduralSpec s;
    s.kind = ProceduralKind::Sky;
    s.width = 256;
    s.sun_diameter_deg = 1.0;
    s.sun_elevation_deg = 20;
    const float sun = float(contrast * 0.6);  // the sky is about 0.6
    s.sun_radiance = {sun, sun, sun};
    const EquirectImage img = generateProcedural(runtime(), s);
    const SpecularChain c = bakeSpecularChain(runtime(), img, 32, {});
    const reference::SourceTexels src = reference::sourceTexels(img);
    for (size_t k = 1; k < c.levels.size(); ++k) {
      const std::vector<double> ref = reference::prefilteredLevel(src, c.levels[k].cube.size, c.levels[k].plan.alpha);
      const ErrorStats e = compareLuminance(c.levels[k].cube.rgb, ref, 0.01);
      std::printf("[ measured ] sun %.0e x sky, level %zu (%s): relRMSE %.3f%%, worst %.2f%%\n", contrast, k,
                  envbake::name(c.levels[k].plan.method), 100 * e.rel_rmse, 100 * e.max_rel_error);
      EXPECT_LE(e.rel_rmse, 0.02) << contrast << " " << k;
      EXPECT_LE(e.max_rel_error, 0.10) << contrast << " " << k;
    }
  }
}

// One texel holds all the energy (a black background): nothing is lost, nothing is NaN.
TEST(Stability, OneTexelHoldsAllTheEnergy) {
  const EquirectImage img = pointMap(128, 1e4f, 0.0f, 10, 30);
  const SpecularChain c = bakeSpecularChain(runtime(), img, 16, {});
  double e0 = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) e0 += img.at(i, j)[1] * equirectRowSolidAngle(j, img.width, img.height);
  for (const SpecularLevel& lv : c.levels)
    for (float v : lv.cube.rgb) ASSERT_TRUE(std::isfinite(v) && v >= 0);
  EXPECT_NEAR(cubeEnergy(c.levels[0].cube) / e0, 1.0, 1e-4);
}

// NaN, +Inf, -Inf and negative texels in a file: sanitised, counted in the manifest, every output finite.
TEST(Stability, NanInfAndNegativeTexelsAreSanitisedAndCounted) {
  const fs::path d = scratchFolder("stability_nan");
  std::vector<float> px(64 * 32 * 3, 0.5f);
  px[3 * 100] = std::numeric_limits<float>::quiet_NaN();
  px[3 * 200 + 1] = std::numeric_limits<float>::infinity();
  px[3 * 300 + 2] = -std::numeric_limits<float>::infinity();
  px[3 * 400] = -2.0f;
  writeExr(d / "bad.exr", 64, 32, px);
  std::ofstream(d / "job.yaml") << "output_dir: .\njobs:\n  - name: n\n    input: bad.exr\n    cube_size: 8\n"
                                   "    cdf: {}\n    formats: [{format: exr}, {format: png}]\n";
  ASSERT_EQ(bake(d / "job.yaml"), 0);
  const json st = readJson(d / "n" / "manifest.json")["input"]["stats"];
  EXPECT_EQ(st["nan_texels"], 1);
  EXPECT_EQ(st["posinf_texels"], 1);
  EXPECT_EQ(st["neginf_texels"], 1);
  EXPECT_EQ(st["negative_texels"], 1);
  checkAllFinite(d / "n");
}

// An all-black map: every product is 0, the CDF is uniform and says so.
TEST(Stability, BlackMapGivesZerosAndAUniformCdf) {
  const fs::path d = scratchFolder("stability_black");
  std::ofstream(d / "job.yaml") << "output_dir: .\njobs:\n  - name: b\n    input: {procedural: constant, value: 0, "
                                   "width: 64}\n    cube_size: 8\n    cdf: {}\n";
  ASSERT_EQ(bake(d / "job.yaml"), 0);
  const json m = readJson(d / "b" / "manifest.json");
  EXPECT_TRUE(m["products"]["cdf"]["uniform"].get<bool>());
  for (const json& f : m["files"])
    if (f["product"] == "specular" || f["product"] == "irradiance") {
      auto in = OIIO::ImageInput::open((d / "b" / f["path"].get<std::string>()).string());
      if (!in || f["format"] != "exr") continue;
      std::vector<float> px(size_t(in->spec().width) * in->spec().height * 3);
      in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data());
      for (float v : px) ASSERT_EQ(v, 0.0f) << f["path"];
    }
  for (const json& c : m["products"]["irradiance"]["sh9"]["radiance"]) EXPECT_EQ(c[0].get<double>(), 0.0);
}

// A constant map: every specular level and the irradiance cube equal the constant; SH9 has only L00.
TEST(Stability, ConstantMapEveryProductIsTheConstant) {
  const fs::path d = scratchFolder("stability_constant");
  std::ofstream(d / "job.yaml") << "output_dir: .\njobs:\n  - name: c\n    input: {procedural: constant, value: 0.75, "
                                   "width: 256}\n    cube_size: 16\n    dfg: false\n    formats: [{format: exr, pixel: float}]\n";
  ASSERT_EQ(bake(d / "job.yaml"), 0);
  const json m = readJson(d / "c" / "manifest.json");
  double worst = 0;
  for (const json& f : m["files"]) {
    if (f["format"] != "exr") continue;
    auto in = OIIO::ImageInput::open((d / "c" / f["path"].get<std::string>()).string());
    std::vector<float> px(size_t(in->spec().width) * in->spec().height * 3);
    in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data());
    for (float v : px) worst = std::max(worst, std::fabs(v / 0.75 - 1.0));
  }
  std::printf("[ measured ] constant map: worst relative deviation over every file %.2e\n", worst);
  EXPECT_LE(worst, 1e-4);
  const json& sh = m["products"]["irradiance"]["sh9"]["radiance"];
  for (size_t b = 1; b < 9; ++b) EXPECT_LE(std::fabs(sh[b][1].get<double>()), 1e-4 * sh[0][1].get<double>()) << b;
}

// Values above the half-float maximum in every half output: clamped and counted, never Inf.
TEST(Stability, HalfOverflowIsClampedInEveryHalfOutput) {
  const fs::path d = scratchFolder("stability_half");
  std::ofstream(d / "job.yaml") << "output_dir: .\njobs:\n  - name: h\n    input: {procedural: point, width: 64, value: 1e9,"
                                   " background: 1e5}\n    cube_size: 8\n    dfg: false\n"
                                   "    formats: [{format: exr}, {format: exr, layout: strip}, {format: exr, layout: equirect}]\n";
  ASSERT_EQ(bake(d / "job.yaml"), 0);
  EXPECT_EQ(checkAllFinite(d / "h"), 65504.0);
  size_t clamped = 0;
  const json m = readJson(d / "h" / "manifest.json");  // a local: a range-for over a temporary's member dangles
  for (const json& f : m["files"]) clamped += f.value("clamped_values", size_t(0));
  EXPECT_GT(clamped, 0u);
}

// Roughness 0 and 1, one level, cubes of 1 and 2, an 8x4 input and a 1000x500 input: every product bakes, finite.
TEST(Stability, TinyAndOddSizes) {
  const fs::path d = scratchFolder("stability_sizes");
  std::vector<float> tiny(8 * 4 * 3, 0.25f), odd(1000 * 500 * 3, 0.5f);
  tiny[5] = 40.0f;
  odd[3 * 1234] = 3000.0f;
  writeExr(d / "tiny.exr", 8, 4, tiny);
  writeExr(d / "odd.exr", 1000, 500, odd);
  std::ofstream(d / "job.yaml") << "output_dir: .\njobs:\n"
                                   "  - {name: c1, input: tiny.exr, cube_size: 1, cdf: {}}\n"
                                   "  - {name: c2, input: tiny.exr, cube_size: 2, specular: {min_face_size: 1}, cdf: {}}\n"
                                   "  - {name: k1, input: odd.exr, specular: {levels: 1}, dfg: false}\n"
                                   "  - {name: odd, input: odd.exr, cube_size: auto, dfg: false, cdf: {}}\n";
  ASSERT_EQ(bake(d / "job.yaml"), 0);
  for (const char* j : {"c1", "c2", "k1", "odd"}) checkAllFinite(d / j);
  EXPECT_EQ(readJson(d / "c2" / "manifest.json")["products"]["specular"]["levels"].size(), 2u);
  EXPECT_EQ(readJson(d / "odd" / "manifest.json")["products"]["specular"]["cube_size"]["face_size"], 256);
}

// envbake chart: the CSV has the columns and a row per method, setting and level; the SVG is XML.
TEST(Chart, WritesTheTableTheChartAndThePage) {
  const fs::path d = scratchFolder("chart");
  std::ofstream(d / "job.yaml") << "output_dir: out\njobs:\n  - name: sky\n    input: {procedural: sky, width: 128}\n"
                                   "    cube_size: 16\n";
  const int rc = std::system((std::string(ENVBAKE_EXE) + " chart --samples 16,64 " + (d / "job.yaml").string() +
                              " > /dev/null 2>&1").c_str());
  ASSERT_EQ(WEXITSTATUS(rc), 0);
  std::ifstream csv(d / "out" / "chart" / "speed_accuracy.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "map,method,samples,level,alpha,seconds,rel_rmse,max_rel_error,bytes");
  int fis = 0, autos = 0, irr = 0, bc6h = 0;
  for (std::string line; std::getline(csv, line);) {
    fis += line.rfind("sky,fis,", 0) == 0;
    autos += line.rfind("sky,auto,", 0) == 0;
    irr += line.rfind("sky,irradiance,", 0) == 0;
    // the auto level BC6H-encoded: 6 faces of 8 x 8, 4 blocks of 16 bytes each
    if (line.rfind("sky,auto+bc6h,", 0) == 0) bc6h += line.substr(line.rfind(',') + 1) == "384";
  }
  EXPECT_EQ(fis, 2);  // two draw counts at the one rough level (cube 16, min face 8: levels 16 and 8)
  EXPECT_EQ(autos, 1);
  EXPECT_EQ(bc6h, 1);
  EXPECT_EQ(irr, 1);
  auto text = [&](const char* file) {
    std::ifstream in(d / "out" / "chart" / file);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const std::string overview = text("speed_accuracy.svg"), map = text("map_sky.svg"), page = text("index.html");
  EXPECT_NE(overview.find("<svg"), std::string::npos);
  EXPECT_NE(overview.find(">sky<"), std::string::npos);  // the whole-chain panel, titled by the map
  // the map's figure: its one rough level, the whole chain and the storage, every curve named
  for (const char* s : {"level 1: roughness 1.00, 8^2 faces", "the whole chain", "storage of the auto levels", ">FIS<",
                        ">quadrature<", ">auto<", ">envbake<", ">rgb9e5<", ">bc6h<", "target 1%"})
    EXPECT_NE(map.find(s), std::string::npos) << s;
  EXPECT_NE(page.find("map_sky.svg"), std::string::npos);
  EXPECT_NE(page.find("class='sortable'"), std::string::npos);
  // the whole chain at five error targets
  const std::string points = text("bake_points.csv");
  EXPECT_EQ(points.rfind("map,who,error_target,seconds,worst_rel_rmse,bytes\n", 0), 0u);
  size_t envbake = 0;
  for (size_t at = points.find("sky,envbake,"); at != std::string::npos; at = points.find("sky,envbake,", at + 1))
    ++envbake;
  EXPECT_EQ(envbake, 5u);
}
