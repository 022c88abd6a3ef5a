// The baked files in a real GPU pipeline: WebGL2 in headless Chromium (SwiftShader), loaded by envbake view's own
// page code through three.js r111, as an engine loads them (docs/real_renderer.md).
//
// One bake (tests/browser: the asymmetric environment, six 64^2 EXR faces, at cube size 32) in float EXR, RGBM PNG
// (Karis: range 6, gamma 2.2), and the Filament (KTX2) and Unity (DDS) presets with their roughness mappings; broken
// copies of it; one envbake view serving them all; one Chromium run of probe.html. Then:
//   - each probe (face centres, corners, edge taps across a seam, interior points, the sun; every level) read by
//     textureLod on the GPU against the CPU's seamless bilinear read of the same file, decoded alike;
//   - every broken copy (faces swapped, a face flipped, a level off by one, a wrong decode) fails that comparison;
//   - preview.png's sphere rows drawn by the viewer's shader against preview.png's CPU shading;
//   - a screenshot of envbake view on the demo bake.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <optional>

#include <unistd.h>

#include "browser/asymmetric_environment.h"
#include "browser/broken_bakes.h"
#include "browser/headless_chromium.h"
#include "browser/stored_cube_read.h"
#include "io/exr_writer.h"
#include "io/image_reader.h"
#include "products/preview.h"
#include "test_support.h"

namespace envbake::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// GPU against CPU, relative to the probe's largest channel (docs/real_renderer.md states both bounds).
constexpr double kFloatTolerance = 1e-3;
constexpr double kRgbmTolerance = 1e-3;
// The sphere rows against preview.png, in sRGB bytes: at most 1 pixel in 10000 more than 2/255 off (where the mirror
// sphere reflects the sun's edge, float and double reflection vectors land on different sides of a texel step), and
// none more than 32/255 off.
constexpr int kSphereWorst = 32;
constexpr double kSphereOver2Fraction = 1e-4;

constexpr int kInputFace = 64, kCubeSize = 32;

const char* kJobFile = R"(output_dir: out
jobs:
  - {name: float, input: {path: 'env_{face}.exr', layout: faces}, cube_size: 32, specular: {levels: 6},
     formats: [{format: exr, pixel: float, layout: faces}]}
  - {name: rgbm, input: {path: 'env_{face}.exr', layout: faces}, cube_size: 32, specular: {levels: 6},
     formats: [{format: png, preset: karis}]}
  - {name: spheres, input: {path: 'env_{face}.exr', layout: faces}, cube_size: 32,
     formats: [{format: exr, pixel: float, layout: faces}]}
  - {name: filament, input: {path: 'env_{face}.exr', layout: faces}, cube_size: 32, formats: [{engine: filament}]}
  - {name: unity, input: {path: 'env_{face}.exr', layout: faces}, cube_size: 32, formats: [{engine: unity}]}
)";

struct Probe {
  Vec3 d;
  int level = 0;
  double w = 0;              // what the page gets as the probe's w: the lod, or the roughness for an engine's lod rule
  bool texelCentre = false;  // d is a texel's centre: the bilinear read is that texel alone
};

// Face coordinates in texels (texel centres at i + 0.5) -> direction (docs/conventions.md).
Vec3 faceDirection(int face, double s, double t, int n) { return cubeDirection(face, 2 * s / n - 1, 2 * t / n - 1); }

// Whether the bilinear footprint at d on a face of n texels reaches past two edges at once (a cube corner): what
// a GPU reads there is implementation-defined (OpenGL ES 3.0 section 3.8.9.1; Vulkan, "Cube map edge handling"),
// so no probe is put there.
bool cornerTap(Vec3 d, int n) {
  const FaceCoord fc = directionToFace(d);
  auto beyond = [n](double a) {
    const double s = (a + 1) * n / 2 - 0.5;
    return std::floor(s) < 0 || std::floor(s) + 1 > n - 1;
  };
  return beyond(fc.a) && beyond(fc.b);
}

// Per level and face: the centre, the four corner texels' centres, four taps a quarter texel from an edge (across
// the seam), two interior points; plus the sun's direction on every level; none where cornerTap.
std::vector<Probe> probesFor(int levels, Vec3 sun) {
  std::vector<Probe> out;
  for (int k = 0; k < levels; ++k) {
    const int n = std::max(kCubeSize >> k, 1);
    const double h = n / 2.0;
    const std::vector<std::pair<double, double>> at = {
        {h, h},           {0.5, 0.5},       {n - 0.5, 0.5},      {0.5, n - 0.5},      {n - 0.5, n - 0.5},
        {h + 0.25, 0.25}, {h + 0.25, n - 0.25}, {0.25, h + 0.25}, {n - 0.25, h + 0.25}, {n * 0.25 + 0.375, n * 0.75 + 0.125},
        {n * 0.7 + 0.125, n * 0.3 + 0.375}};
    for (int f = 0; f < 6; ++f)
      for (const auto& [s, t] : at) {
        const bool centre = s - std::floor(s) == 0.5 && t - std::floor(t) == 0.5;
        if (!cornerTap(faceDirection(f, s, t, n), n)) out.push_back({faceDirection(f, s, t, n), k, double(k), centre});
      }
    if (!cornerTap(sun, n)) out.push_back({sun, k, double(k)});
  }
  return out;
}

json probeJson(const std::vector<Probe>& probes) {
  json a = json::array();
  for (const Probe& p : probes) a.push_back({p.d.x, p.d.y, p.d.z, p.w});
  return a;
}

struct CaseResult {
  double worst = 0;
  std::string where;
};

std::string describe(const Probe& p, const std::array<double, 3>& gpu, const std::array<double, 3>& cpu) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "level %d, d (%.4f, %.4f, %.4f): GPU (%.5g, %.5g, %.5g), CPU (%.5g, %.5g, %.5g)",
                p.level, p.d.x, p.d.y, p.d.z, gpu[0], gpu[1], gpu[2], cpu[0], cpu[1], cpu[2]);
  return buf;
}

CaseResult compare(const json& values, const std::vector<Probe>& probes, const StoredChain& truth) {
  CaseResult r;
  for (size_t i = 0; i < probes.size(); ++i) {
    const std::array<double, 3> cpu = readStored(truth, probes[i].level, probes[i].d);
    const std::array<double, 3> gpu{values[i][0], values[i][1], values[i][2]};
    const double scale = std::max({std::fabs(cpu[0]), std::fabs(cpu[1]), std::fabs(cpu[2]), 1e-6});
    double e = 0;
    for (int c = 0; c < 3; ++c) e = std::max(e, std::isfinite(gpu[c]) ? std::fabs(gpu[c] - cpu[c]) / scale : 1e9);
    if (e > r.worst) r = {e, describe(probes[i], gpu, cpu)};
  }
  return r;
}

// The sun's direction: the centre of the brightest texel of level 0.
Vec3 sunDirection(const StoredChain& c) {
  const CubeMap& m = c.levels.at(0).rgb;
  int bf = 0, bi = 0, bj = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < m.size; ++j)
      for (int i = 0; i < m.size; ++i)
        if (m.at(f, i, j)[0] > m.at(bf, bi, bj)[0]) bf = f, bi = i, bj = j;
  return faceDirection(bf, bi + 0.5, bj + 0.5, m.size);
}

struct Viewer {
  Spawned process;
  std::string url;
};

std::optional<Viewer> startViewer(const std::vector<fs::path>& jobs, const fs::path& log) {
  std::vector<std::string> args{"view"};
  for (const fs::path& j : jobs) args.push_back(j.string());
  Viewer v{spawnEnvbake(args, log), ""};
  if (!waitForLog(v.process, "http://127.0.0.1:", 60)) return std::nullopt;
  const std::string text = readText(log);
  const size_t a = text.find("http://");
  v.url = text.substr(a, text.find('\n', a) - a);
  return v;
}

int stopViewer(const Viewer& v) {
  kill(v.process.pid, SIGTERM);
  return waitExit(v.process);
}

// ---- the one bake, the one server and the one Chromium run the tests share -----------------------------------

struct Shared {
  fs::path dir;  // this test process's own folder, removed when the process ends
  Shared() = default;
  Shared(const Shared&) = delete;
  Shared& operator=(const Shared&) = delete;
  ~Shared() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
  std::vector<Probe> probes;
  std::map<std::string, std::vector<Probe>> enginePresetProbes;  // by job: at each level's stated roughness
  json result;      // what probe.html wrote
  std::string dom;  // Chromium's dump, for messages
  std::string skip, failure;
};

// The probes at each level's stated roughness (the page turns it into the engine's lod).
std::vector<Probe> presetProbesFor(const fs::path& job, Vec3 sun) {
  std::ifstream in(job / "manifest.json");
  const json levels = json::parse(in)["products"]["specular"]["levels"];
  std::vector<Probe> out;
  for (const Probe& p : probesFor(int(levels.size()), sun))
    out.push_back({p.d, p.level, levels[p.level]["roughness"].get<double>(), p.texelCentre});
  return out;
}

void bakeJobs(Shared& s) {
  const CubeMap env = asymmetricEnvironment(kInputFace);
  for (int f = 0; f < 6; ++f)
    writeExrRgb((s.dir / ("env_" + std::string(faceFileSuffix(f)) + ".exr")).string(), kInputFace, kInputFace,
                env.at(f, 0, 0), ExrSettings{ExrPixel::Float, ExrCompression::Zip});
  std::ofstream(s.dir / "job.yaml") << kJobFile;
  const CommandResult bake = runEnvbake("bake -q " + (s.dir / "job.yaml").string());
  if (bake.code != 0) throw std::runtime_error("bake failed:\n" + bake.output);
  const fs::path out = s.dir / "out";
  swapFacesX(out / "float", out / "swapped", ".exr");
  flipFaceY(out / "float", out / "flipped");
  levelOffByOne(out / "float", out / "level_off");
  wrongDecodeGamma(out / "rgbm", out / "wrong_decode");
  swapFacesX(out / "rgbm", out / "swapped_rgbm", ".png");
}

// The folders envbake view serves, in this order: /jobs/0 is the float job, which also holds probe.html.
const std::vector<std::string> kServed = {"float",     "rgbm",         "filament",     "unity",  "swapped", "flipped",
                                          "level_off", "wrong_decode", "swapped_rgbm", "spheres"};
int served(const std::string& name) { return int(std::find(kServed.begin(), kServed.end(), name) - kServed.begin()); }

json casesJson(const Shared& s) {
  json cases = json::array();
  auto add = [&](const std::string& name, const std::string& format, const std::vector<Probe>& probes,
                 const char* rule = nullptr) {
    json c{{"name", name}, {"job", served(name)}, {"format", format}, {"probes", probeJson(probes)}};
    if (rule) c["lod_rule"] = rule;
    cases.push_back(c);
  };
  for (const char* name : {"float", "swapped", "flipped", "level_off"}) add(name, "exr", s.probes);
  for (const char* name : {"rgbm", "wrong_decode", "swapped_rgbm"}) add(name, "png", s.probes);
  add("filament", "ktx2", s.enginePresetProbes.at("filament"), "filament");
  add("unity", "dds", s.enginePresetProbes.at("unity"), "unity");
  json linear = cases[cases.size() - 2];
  linear["name"] = "filament_read_linearly";
  linear["lod_rule"] = "envbake";
  cases.push_back(linear);
  int width = 0;
  std::ifstream in(s.dir / "out" / "spheres" / "manifest.json");
  const json manifest = json::parse(in);
  for (const json& f : manifest["files"])
    if (f.value("product", "") == "preview") width = f["width"];
  return {{"cases", cases}, {"spheres", {{"job", served("spheres")}, {"width", width}}}};
}

void runProbePage(Shared& s) {
  const fs::path out = s.dir / "out";
  const StoredChain good = readStoredChain(out / "float", "exr");
  const Vec3 sun = sunDirection(good);
  s.probes = probesFor(int(good.levels.size()), sun);
  for (const char* preset : {"filament", "unity"}) s.enginePresetProbes[preset] = presetProbesFor(out / preset, sun);
  for (const char* f : {"probe.html", "probe.js"})
    fs::copy_file(fs::path(ENVBAKE_SOURCE_DIR) / "tests" / "browser" / f, out / "float" / f);
  std::ofstream(out / "float" / "cases.json") << casesJson(s).dump();
  std::vector<fs::path> jobs;
  for (const std::string& name : kServed) jobs.push_back(out / name);
  const auto viewer = startViewer(jobs, s.dir / "view.log");
  if (!viewer) throw std::runtime_error("envbake view did not start:\n" + readText(s.dir / "view.log"));
  s.dom = dumpDom(viewer->url + "jobs/0/probe.html");
  stopViewer(*viewer);
  const std::string text = elementText(s.dom, "result");
  s.result = json::parse(text.empty() || text == "pending" ? "{\"error\": \"the page wrote no result\"}" : text);
  if (s.result.contains("error")) throw std::runtime_error("probe.html: " + s.result["error"].get<std::string>());
}

void prepare(Shared& s) {
  s.skip = browserMissing();
  if (!s.skip.empty()) return;
  s.dir = scratchFolder("browser_" + std::to_string(getpid()));  // ctest runs each test in its own process
  try {
    bakeJobs(s);
    runProbePage(s);
  } catch (const std::exception& e) {
    s.failure = e.what();
  }
}

Shared& shared() {
  static Shared s;
  static const bool prepared = (prepare(s), true);
  (void)prepared;
  return s;
}

#define ENVBAKE_BROWSER_READY(s)                                 \
  Shared& s = shared();                                          \
  if (!s.skip.empty()) GTEST_SKIP() << s.skip;                   \
  ASSERT_TRUE(s.failure.empty()) << s.failure

const json& caseResult(const Shared& s, const std::string& name) {
  for (const json& c : s.result["cases"])
    if (c["name"] == name) return c;
  throw std::runtime_error("no case " + name);
}

CaseResult measure(const std::string& name, const std::string& truthJob, const std::string& format,
                   const std::vector<Probe>& probes) {
  const Shared& s = shared();
  const StoredChain truth = readStoredChain(s.dir / "out" / truthJob, format);
  const CaseResult r = compare(caseResult(s, name)["values"], probes, truth);
  std::printf("[ measured ] %s: %zu probes, worst GPU-CPU %.3g relative at %s\n", name.c_str(), probes.size(),
              r.worst, r.where.c_str());
  return r;
}

TEST(RealRenderer, FloatLevelsReadOnTheGpuAsOnTheCpu) {
  ENVBAKE_BROWSER_READY(s);
  EXPECT_LE(measure("float", "float", "exr", s.probes).worst, kFloatTolerance);
}

// RGBM's stated precision (host/io/ldr_encoding.h): a texel within (1 + 0.5/127.5)^g - 1 of its largest channel.
double rgbmBound(double gamma) { return std::pow(1 + 0.5 / 127.5, gamma) - 1; }

// The GPU's RGBM reads against the same bake's float EXR at texel centres, where a bilinear read is one texel: within
// the encoding's bound, except texels above RGBM's top (range^g), which clip and are counted in the manifest.
CaseResult rgbmAgainstFloat(const Shared& s, double* bound) {
  const StoredChain rgbm = readStoredChain(s.dir / "out" / "rgbm", "png");
  const StoredChain floats = readStoredChain(s.dir / "out" / "float", "exr");
  *bound = rgbmBound(rgbm.gamma);
  const double top = std::pow(rgbm.range, rgbm.gamma);
  const json& values = caseResult(s, "rgbm")["values"];
  CaseResult r;
  int compared = 0;
  for (size_t i = 0; i < s.probes.size(); ++i) {
    const Probe& p = s.probes[i];
    const std::array<double, 3> f = readStored(floats, p.level, p.d);
    const double scale = std::max({f[0], f[1], f[2]});
    if (!p.texelCentre || scale > top) continue;
    ++compared;
    const std::array<double, 3> gpu{values[i][0], values[i][1], values[i][2]};
    double e = 0;
    for (int c = 0; c < 3; ++c) e = std::max(e, std::fabs(gpu[c] - f[c]) / scale);
    if (e > r.worst) r = {e, describe(p, gpu, f)};
  }
  std::printf("[ measured ] rgbm against the float bake at %d texel centres: worst %.3g of the largest channel "
              "(bound %.3g) at %s\n", compared, r.worst, *bound, r.where.c_str());
  return r;
}

TEST(RealRenderer, RgbmLevelsDecodeOnTheGpuAsOnTheCpu) {
  ENVBAKE_BROWSER_READY(s);
  EXPECT_LE(measure("rgbm", "rgbm", "png", s.probes).worst, kRgbmTolerance);
  double bound = 0;
  EXPECT_LE(rgbmAgainstFloat(s, &bound).worst, bound);
}

// An engine preset's container read by that engine's lod rule on the GPU: at each level's stated roughness, it reads
// that level. Filament's KTX2 (RGBA16F, lod = (K - 1) r (2 - r)) and Unity's DDS (RGBA16F, lod = 6 r (1.7 - 0.7 r));
// Filament's file read by envbake's linear rule does not (the rules differ between the first and the last level).
TEST(RealRenderer, EnginePresetsReadEachLevelAtItsRoughnessByTheEnginesLodRule) {
  ENVBAKE_BROWSER_READY(s);
  EXPECT_LE(measure("filament", "filament", "ktx2", s.enginePresetProbes.at("filament")).worst, kFloatTolerance);
  EXPECT_LE(measure("unity", "unity", "dds", s.enginePresetProbes.at("unity")).worst, kFloatTolerance);
  EXPECT_GT(measure("filament_read_linearly", "filament", "ktx2", s.enginePresetProbes.at("filament")).worst,
            10 * kFloatTolerance);
}

// Each broken copy against the good bake's files: the comparison must fail, by far.
TEST(RealRenderer, EveryBrokenBakeFailsTheComparison) {
  ENVBAKE_BROWSER_READY(s);
  for (const char* name : {"swapped", "flipped", "level_off"})
    EXPECT_GT(measure(name, "float", "exr", s.probes).worst, 10 * kFloatTolerance) << name;
  for (const char* name : {"wrong_decode", "swapped_rgbm"})
    EXPECT_GT(measure(name, "rgbm", "png", s.probes).worst, 10 * kRgbmTolerance) << name;
}

// ---- the sphere rows against preview.png ---------------------------------------------------------------------

std::vector<uint8_t> fromBase64(const std::string& in) {
  static const std::string abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : in) {
    const size_t v = abc.find(c);
    if (v == std::string::npos) continue;  // '=' padding
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(uint8_t((acc >> bits) & 0xff));
    }
  }
  return out;
}

struct PixelDiff {
  int worst = 0, x = 0, y = 0, over1 = 0, over2 = 0, pixels = 0;
};

// The GPU's rows (top row first) against the preview's rows from y0 on, channel by channel.
PixelDiff diffRows(const std::vector<uint8_t>& gpu, int width, int height, const ImagePixels& preview, int y0) {
  PixelDiff d;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      int e = 0;
      for (int c = 0; c < 3; ++c)
        e = std::max(e, std::abs(int(gpu[(size_t(y) * width + x) * 4 + c]) -
                                 int(preview.bytes[(size_t(y0 + y) * preview.width + x) * preview.channels + c])));
      ++d.pixels;
      d.over1 += e > 1;
      d.over2 += e > 2;
      if (e > d.worst) d = {e, x, y0 + y, d.over1, d.over2, d.pixels};
    }
  return d;
}

// The viewer's sphere shader, drawing preview.png's two sphere rows from the float EXR files, the irradiance cube
// and the DFG LUT, against preview.png (the CPU's shading of the bake's float levels).
TEST(RealRenderer, SphereRowsMatchThePreviewsCpuShading) {
  ENVBAKE_BROWSER_READY(s);
  const json& sp = s.result["spheres"];
  const int width = sp["width"], height = sp["height"];
  const std::vector<uint8_t> gpu = fromBase64(sp["rgba_base64"].get<std::string>());
  ASSERT_EQ(gpu.size(), size_t(width) * height * 4);
  const fs::path job = s.dir / "out" / "spheres";
  const ImagePixels preview = readImagePixels((job / "preview.png").string(), SampleRead::U8);
  const int levels = int(readStoredChain(job, "exr").levels.size());
  const PreviewLayout layout = previewLayout(levels, true);
  ASSERT_EQ(preview.width, width);
  ASSERT_EQ(layout.metal[0].y + height, preview.height);
  const PixelDiff d = diffRows(gpu, width, height, preview, layout.metal[0].y);
  std::printf("[ measured ] spheres: %d pixels, worst %d/255 at preview.png (%d, %d); %d pixels over 1, %d over 2\n",
              d.pixels, d.worst, d.x, d.y, d.over1, d.over2);
  EXPECT_LE(d.worst, kSphereWorst) << "at preview.png (" << d.x << ", " << d.y << ")";
  EXPECT_LE(d.over2, kSphereOver2Fraction * d.pixels) << "pixels more than 2/255 off";
}

// ---- envbake view on the demo bake ------------------------------------------------------------------------------

// The page draws the sky and the spheres of configs/demo.yaml's bake (state "drawn", no error), and its screenshot
// is written beside the test's files as viewer.png, the path printed (docs/images/viewer.png is one such;
// docs/real_renderer.md).
TEST(RealRenderer, ViewerDrawsTheDemoBake) {
  const std::string missing = browserMissing();
  if (!missing.empty()) GTEST_SKIP() << missing;
  const fs::path dir = scratchFolder("browser_demo");
  const CommandResult bake = runEnvbake("bake -q --out " + dir.string() + " " + ENVBAKE_SOURCE_DIR + "/configs/demo.yaml");
  ASSERT_EQ(bake.code, 0) << bake.output;
  const auto viewer = startViewer({dir / "demo"}, dir / "view.log");
  ASSERT_TRUE(viewer) << readText(dir / "view.log");
  const std::string url = viewer->url + "?yaw=3.7&pitch=0.35";
  const std::string dom = dumpDom(url);
  screenshot(url, dir / "viewer.png", 1280, 800);
  EXPECT_EQ(stopViewer(*viewer), 0);
  EXPECT_NE(dom.find("data-state=\"drawn\""), std::string::npos) << elementText(dom, "status");
  const ImagePixels shot = readImagePixels((dir / "viewer.png").string(), SampleRead::U8);
  ASSERT_EQ(shot.width, 1280);
  // The sky fills the top left, the spheres the bottom left: both differ from the page's background.
  auto px = [&](int x, int y, int c) { return int(shot.bytes[(size_t(y) * shot.width + x) * shot.channels + c]); };
  EXPECT_GT(px(300, 100, 2), 100) << "the sky is not drawn";
  std::printf("[ measured ] viewer screenshot: %s (sky pixel (300, 100) = %d %d %d)\n", (dir / "viewer.png").c_str(),
              px(300, 100, 0), px(300, 100, 1), px(300, 100, 2));
}

}  // namespace
}  // namespace envbake::test
