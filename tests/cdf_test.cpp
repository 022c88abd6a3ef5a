// Importance-sampling tables (kernels/cdf.cl, host/stages/cdf.cpp) against the double-precision reference
// (host/reference/cdf.cpp), and the exported files proven by sampling statistics through host/stages/cdf_sampler.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "stages/cdf.h"
#include "stages/cdf_sampler.h"
#include "core/conventions.h"
#include "io/map_loader.h"
#include "reference/cdf.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

fs::path scratchDir(const std::string& name) { return envbake::test::scratchFolder("cdf_test_" + name); }

// Upper tail of the chi-square distribution, by the Wilson-Hilferty normal approximation (good for dof >= 30).
double chiSquarePValue(double chi2, int dof) {
  const double k = dof, z = (std::cbrt(chi2 / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

struct SamplingCheck {
  double chi2 = 0, p = 0, estimate_error = 0;
  int dof = 0;
  size_t pdf_mismatches = 0;
};

// 10^6 draws; chi-square over a 32 x 16 grid of cells against the reference probabilities (cells expecting fewer
// than 5 draws pooled into one); pdf(sample) against the returned pdf; and the Monte Carlo estimate of the integral
// of the sampled weight's luminance (the map's luminance times solid angle, or its compensated form) against its
// exact sum.
SamplingCheck checkSampling(const EnvironmentSampler& s, const EquirectImage& grid, const reference::CdfReference& ref,
                            bool alias, bool compensated) {
  const int W = grid.width, H = grid.height, cw = 32, ch = 16, n = 1000000;
  std::vector<double> expected(cw * ch, 0.0), observed(cw * ch, 0.0);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) expected[(j * ch / H) * cw + i * cw / W] += ref.probability[size_t(j) * W + i] * n;
  double mean = 0, area = 0;
  std::vector<double> y(size_t(W) * H);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const float* p = grid.at(i, j);
      y[size_t(j) * W + i] = std::max(0.0, luminance(p[0], p[1], p[2]));
      mean += y[size_t(j) * W + i] * equirectRowSolidAngle(j, W, H);
      area += equirectRowSolidAngle(j, W, H);
    }
  mean /= area;
  double exact = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const double v = compensated ? std::max(0.0, y[size_t(j) * W + i] - mean) : y[size_t(j) * W + i];
      exact += v * equirectRowSolidAngle(j, W, H);
    }
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  SamplingCheck c;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double u1 = uni(rng), u2 = uni(rng);
    const EnvironmentSampler::Sample smp = alias ? s.sampleAlias(u1, u2) : s.sample(u1, u2);
    const UV uv = directionToEquirect(smp.dir);
    const int i = std::clamp(int(uv.u * W), 0, W - 1), j = std::clamp(int(uv.v * H), 0, H - 1);
    observed[(j * ch / H) * cw + i * cw / W] += 1;
    const double p = s.pdf(smp.dir);
    if (std::fabs(p - smp.pdf) > 1e-4 * smp.pdf) ++c.pdf_mismatches;
    const double v = compensated ? std::max(0.0, y[size_t(j) * W + i] - mean) : y[size_t(j) * W + i];
    if (smp.pdf > 0) sum += v / smp.pdf;
  }
  double pooledE = 0, pooledO = 0;
  int bins = 0;
  for (int b = 0; b < cw * ch; ++b) {
    if (expected[b] < 5) {
      pooledE += expected[b];
      pooledO += observed[b];
      continue;
    }
    c.chi2 += (observed[b] - expected[b]) * (observed[b] - expected[b]) / expected[b];
    ++bins;
  }
  if (pooledE >= 5) {
    c.chi2 += (pooledO - pooledE) * (pooledO - pooledE) / pooledE;
    ++bins;
  }
  c.dof = std::max(bins - 1, 1);
  c.p = chiSquarePValue(c.chi2, c.dof);
  c.estimate_error = exact > 0 ? (sum / n) / exact - 1.0 : 0.0;
  return c;
}

void checkTablesAgainstReference(const CdfTables& t, const reference::CdfReference& r, const char* label) {
  double worst = 0;
  for (int j = 0; j < t.height; ++j) {
    const float* c = &t.conditional[size_t(j) * (t.width + 1)];
    ASSERT_EQ(c[0], 0.0f) << label << " row " << j;
    ASSERT_EQ(c[t.width], 1.0f) << label << " row " << j;
    for (int i = 0; i < t.width; ++i) ASSERT_LE(c[i], c[i + 1]) << label << " row " << j << " col " << i;
    for (int i = 0; i <= t.width; ++i)
      worst = std::max(worst, std::fabs(c[i] - r.conditional[size_t(j) * (t.width + 1) + i]));
  }
  ASSERT_EQ(t.marginal.front(), 0.0f);
  ASSERT_EQ(t.marginal.back(), 1.0f);
  double worstM = 0;
  for (int j = 0; j <= t.height; ++j) {
    if (j < t.height) {
      ASSERT_LE(t.marginal[j], t.marginal[j + 1]);
    }
    worstM = std::max(worstM, std::fabs(t.marginal[j] - r.marginal[j]));
  }
  std::printf("[ measured ] CDF %s %dx%d: conditional max |dev - ref| %.2e, marginal %.2e, integral rel %.2e, "
              "kernels %.0f ms, host %.0f ms\n",
              label, t.width, t.height, worst, worstM, t.integral / r.integral - 1, t.kernel_ms, t.host_ms);
  // The compensated variant subtracts the mean weight in float on the device, which cancels digits in texels
  // close to the mean: on venice_sunset_512 its conditional is 1.8e-6 off, the plain tables under 2e-7.
  EXPECT_LE(worst, t.compensated ? 3e-6 : 1e-6) << label;
  EXPECT_LE(worstM, 1e-6) << label;
  EXPECT_NEAR(t.integral / r.integral, 1.0, 1e-6) << label;
}

void checkExportsBySampling(const EquirectImage& grid, const CdfSettings& s, const std::string& label) {
  const CdfTables t = buildCdfTables(runtime(), grid, s);
  const reference::CdfReference r = reference::cdfTables(grid, s.mis_compensation);
  checkTablesAgainstReference(t, r, label.c_str());
  const fs::path d = scratchDir(label);
  writeCdfBinary((d / "cdf.bin").string(), t);
  writeCdfExr((d / "conditional.exr").string(), t.height, t.width + 1, t.conditional.data());
  writeCdfExr((d / "marginal.exr").string(), 1, t.height + 1, t.marginal.data());
  if (s.alias) {
    writeCdfExr((d / "alias_probability.exr").string(), t.height, t.width, t.alias_probability.data());
    writeCdfExrIndex((d / "alias_index.exr").string(), t.height, t.width, t.alias_index.data());
  }
  const EnvironmentSampler bin = EnvironmentSampler::fromBinary((d / "cdf.bin").string());
  const EnvironmentSampler exr = s.alias ? EnvironmentSampler::fromExr((d / "conditional.exr").string(),
                                                                       (d / "marginal.exr").string(),
                                                                       (d / "alias_probability.exr").string(),
                                                                       (d / "alias_index.exr").string())
                                         : EnvironmentSampler::fromExr((d / "conditional.exr").string(),
                                                                       (d / "marginal.exr").string());
  for (auto [sampler, from] : {std::pair{&bin, "binary"}, {&exr, "EXR"}}) {
    const SamplingCheck c = checkSampling(*sampler, grid, r, s.alias, s.mis_compensation);
    std::printf("[ measured ] sampling %s via %s%s: chi-square %.1f with %d dof, p = %.3f; pdf mismatches %zu of "
                "10^6; Monte Carlo integral %+.3f%%\n",
                label.c_str(), from, s.alias ? " (alias)" : "", c.chi2, c.dof, c.p, c.pdf_mismatches,
                100 * c.estimate_error);
    EXPECT_GT(c.p, 1e-3) << label << " " << from;
    EXPECT_LE(c.pdf_mismatches, 10u) << label << " " << from;
    EXPECT_LE(std::fabs(c.estimate_error), 0.01) << label << " " << from;
  }
  fs::remove_all(d);
}

EquirectImage oneBrightTexel() { return pointMap(256, 1e5f, 0.05f, 25, 70); }

}  // namespace

TEST(Cdf, RealMapTablesAndSampling) {
  const EquirectImage grid = cdfGrid(loadMap(dataMap("pedestrian_overpass_512.hdr")).image, 512);
  checkExportsBySampling(grid, {}, "pedestrian_overpass");
}

TEST(Cdf, OneBrightTexelTablesAndSampling) { checkExportsBySampling(cdfGrid(oneBrightTexel(), 256), {}, "one_bright_texel"); }

TEST(Cdf, CompensatedAndAliasVariants) {
  const EquirectImage grid = cdfGrid(loadMap(dataMap("venice_sunset_512.hdr")).image, 512);
  CdfSettings comp;
  comp.mis_compensation = true;
  checkExportsBySampling(grid, comp, "venice_compensated");
  CdfSettings alias;
  alias.alias = true;
  checkExportsBySampling(grid, alias, "venice_alias");
  alias.mis_compensation = true;
  checkExportsBySampling(cdfGrid(oneBrightTexel(), 256), alias, "one_bright_texel_compensated_alias");
}

TEST(Cdf, GridResamplingKeepsEnergyAndTurnsWithTheYaw) {
  EquirectImage img = loadMap(dataMap("KernerEnvLatLong_512.exr")).image;  // yaw -90 (OpenEXR latlong)
  auto energy = [](const EquirectImage& g) {
    double e = 0;
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i) {
        const float* p = g.at(i, j);
        e += luminance(p[0], p[1], p[2]) * equirectRowSolidAngle(j, g.width, g.height);
      }
    return e;
  };
  const double e0 = energy(img);
  for (int w : {1024, 512, 600, 2048}) {
    const EquirectImage g = cdfGrid(img, w);
    std::printf("[ measured ] CDF grid %d from %dx%d yaw %g: energy %+.2e\n", w, img.width, img.height, img.yaw_deg,
                energy(g) / e0 - 1);
    EXPECT_NEAR(energy(g) / e0, 1.0, 1e-5) << w;
  }
  // A 90-degree yaw on the own grid is an exact shift of a quarter of the columns.
  img.yaw_deg = 90;
  const EquirectImage g = cdfGrid(img, img.width);
  for (int j = 0; j < img.height; j += 37)
    for (int i = 0; i < img.width; i += 53) {
      const int src = (i + img.width / 4) % img.width;  // world phi = source phi - yaw
      EXPECT_FLOAT_EQ(g.at(i, j)[1], img.at(src, j)[1]);
    }
}

TEST(Cdf, BlackMapIsUniformAndZeroRowsAreNeverSelected) {
  EquirectImage black = constantMap(64, {0, 0, 0});
  const CdfTables t = buildCdfTables(runtime(), black, {});
  EXPECT_TRUE(t.uniform);
  const fs::path d = scratchDir("black");
  writeCdfBinary((d / "cdf.bin").string(), t);
  const EnvironmentSampler s = EnvironmentSampler::fromBinary((d / "cdf.bin").string());
  for (double u : {0.1, 0.5, 0.9}) {
    const auto smp = s.sample(u, 1.0 - u);
    // Uniform over the sphere, up to the piecewise-constant density over (u, v) within a row (64 x 32 grid).
    EXPECT_NEAR(smp.pdf * 4 * kPi, 1.0, 0.05) << u;
  }
  // The poles: no division by zero, density 0.
  EXPECT_EQ(s.pdf({0, 1, 0}), 0.0);
  EXPECT_EQ(s.pdf({0, -1, 0}), 0.0);
  // Top half black: no draw lands there.
  EquirectImage half = constantMap(64, {1, 1, 1});
  for (int j = 0; j < half.height / 2; ++j)
    for (int i = 0; i < half.width; ++i) std::fill_n(half.at(i, j), 3, 0.0f);
  const CdfTables th = buildCdfTables(runtime(), half, {});
  writeCdfBinary((d / "half.bin").string(), th);
  const EnvironmentSampler sh = EnvironmentSampler::fromBinary((d / "half.bin").string());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int k = 0; k < 100000; ++k) ASSERT_LT(sh.sample(uni(rng), uni(rng)).dir.y, 1e-6);
  fs::remove_all(d);
}

TEST(Cdf, BakedFilesAreListedWithArrayAndShapeAndSampleable) {
  const fs::path d = scratchDir("bake");
  std::ofstream(d / "job.yaml") <<
        "output_dir: .\njobs:\n  - name: c\n    input: {procedural: sky, width: 128}\n    specular: false\n"
        "    irradiance: false\n    dfg: false\n    cdf: {alias: true, width: 64}\n"
        "  - name: black\n    input: {procedural: constant, value: 0, width: 32}\n    specular: false\n"
        "    irradiance: false\n    dfg: false\n    cdf: {}\n";
  const std::string cmd = std::string(ENVBAKE_EXE) + " bake -q " + (d / "job.yaml").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  auto manifest = [](const fs::path& p) { return json::parse(std::ifstream(p)); };
  const json m = manifest(d / "c" / "manifest.json");
  std::map<std::string, json> byArray;
  for (const json& f : m["files"])
    if (f["product"] == "cdf") byArray[f["array"].get<std::string>()] = f;
  ASSERT_EQ(byArray.size(), 7u);  // all (binary), conditional, marginal, row_integrals, pdf, alias x 2
  EXPECT_EQ(byArray["conditional"]["shape"], json({32, 65}));
  EXPECT_EQ(byArray["marginal"]["shape"], json({1, 33}));
  EXPECT_EQ(byArray["alias_index"]["pixel"], "uint32");
  EXPECT_EQ(m["products"]["cdf"]["width"], 64);
  EXPECT_GT(m["products"]["cdf"]["integral"].get<double>(), 0.0);
  const EnvironmentSampler s = EnvironmentSampler::fromBinary((d / "c" / "cdf" / "cdf.bin").string());
  EXPECT_TRUE(s.hasAlias());
  const auto smp = s.sample(0.3, 0.7);
  EXPECT_NEAR(s.pdf(smp.dir), smp.pdf, 1e-5 * smp.pdf);
  const json b = manifest(d / "black" / "manifest.json");
  EXPECT_TRUE(b["products"]["cdf"]["uniform"].get<bool>());
  bool warned = false;
  for (auto& w : b["warnings"]) warned |= w.get<std::string>().find("uniform distribution") != std::string::npos;
  EXPECT_TRUE(warned);
}

