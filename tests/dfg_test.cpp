// The DFG LUT on the device (kernels/dfg.cl) against the quadrature reference (host/reference/dfg.cpp), its
// known limits and its files.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>

#include "stages/dfg.h"
#include "reference/dfg.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;
namespace fs = std::filesystem;

namespace {

double texelNoV(int i, int size) { return (i + 0.5) / size; }
double texelRoughness(int j, int size) { return (j + 0.5) / size; }

// Reference values of every texel of a size x size table, same layout as DfgLut::rg; computed once per table.
const std::vector<double>& referenceLut(int size, bool multiscatter) {
  static std::map<std::pair<int, bool>, std::vector<double>> cache;
  auto& ref = cache[{size, multiscatter}];
  if (ref.empty()) {
    ref.resize(size_t(size) * size * 2);
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        const auto v = reference::dfgTexel(texelNoV(i, size), texelRoughness(j, size), multiscatter);
        ref[2 * (size_t(j) * size + i)] = v[0];
        ref[2 * (size_t(j) * size + i) + 1] = v[1];
      }
  }
  return ref;
}

// The 128 x 128 tables at the default settings, baked once.
const DfgLut& lut128(bool multiscatter) {
  static const DfgLut single = bakeDfgLut(runtime(), 128, false), multi = bakeDfgLut(runtime(), 128, true);
  return multiscatter ? multi : single;
}

struct LutError {
  double max_abs[2] = {0, 0};  // per channel
  size_t worst[2] = {0, 0};    // texel
  double kernel_ms = 0;
};

LutError measure(int size, bool multiscatter, int samples, DfgSampling sampling = DfgSampling::VisibleNormals) {
  const DfgLut lut = bakeDfgLut(runtime(), size, multiscatter, samples, sampling);
  const std::vector<double>& ref = referenceLut(size, multiscatter);
  LutError e;
  e.kernel_ms = lut.kernel_ms;
  for (size_t t = 0; t < size_t(size) * size; ++t)
    for (int ch = 0; ch < 2; ++ch) {
      const double d = std::fabs(lut.rg[2 * t + ch] - ref[2 * t + ch]);
      if (d > e.max_abs[ch]) e.max_abs[ch] = d, e.worst[ch] = t;
    }
  std::printf("[ measured ] DFG %s %s %dx%d, N %d: max abs err R %.2e (n.v %.3f r %.3f), G %.2e (n.v %.3f r %.3f), "
              "kernel %.1f ms\n",
              dfgSamplingName(sampling), multiscatter ? "multiscatter" : "single", size, size, samples, e.max_abs[0],
              texelNoV(int(e.worst[0] % size), size), texelRoughness(int(e.worst[0] / size), size), e.max_abs[1],
              texelNoV(int(e.worst[1] % size), size), texelRoughness(int(e.worst[1] / size), size), e.kernel_ms);
  return e;
}

std::vector<float> readBack(const std::string& path, OIIO::ImageSpec* specOut) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  *specOut = spec;
  std::vector<float> px(size_t(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data())) << in->geterror();
  return px;
}

}  // namespace

// Measured 3.2e-4 (both variants, both sizes, N = 4096, PoCL): the quasi-Monte Carlo error, falling as about 1 / N.
constexpr double kMaxAbsError = 5e-4;

TEST(DfgLut, MatchesReferenceOnEveryTexel) {
  for (bool multiscatter : {false, true})
    for (int size : {16, 32}) {
      const LutError e = measure(size, multiscatter, kDfgSamples);
      EXPECT_LT(e.max_abs[0], kMaxAbsError) << size << (multiscatter ? " multiscatter" : " single");
      EXPECT_LT(e.max_abs[1], kMaxAbsError) << size << (multiscatter ? " multiscatter" : " single");
    }
}

TEST(DfgLut, ErrorAgainstSampleCount) {
  // The record behind kDfgSamples and the default sampling: the 32 x 32 single-scatter table's error as N grows,
  // for visible normals and for Filament's half vectors.
  for (DfgSampling sampling : {DfgSampling::VisibleNormals, DfgSampling::HalfVectors}) {
    double previous = 1;
    for (int n : {256, 1024, 4096, 16384}) {
      const LutError e = measure(32, false, n, sampling);
      const double worst = std::max(e.max_abs[0], e.max_abs[1]);
      EXPECT_LT(worst, previous) << dfgSamplingName(sampling) << " " << n;  // more samples, less error
      previous = worst;
    }
  }
}

TEST(DfgLut, ReferenceConvergesUnderDoubling) {
  // The texels where the quadrature converges slowest: grazing and rough, head-on (the n.l = 0 cut lies at one u
  // for every phi), and mid-range.
  const std::pair<double, double> where[] = {{0.5 / 32, 0.8}, {0.5 / 32, 0.5}, {1.0, 1.0}, {0.3, 0.3}, {0.9, 0.05}};
  double worst = 0;
  for (auto [NoV, r] : where) {
    const auto a = reference::dfgTexel(NoV, r, false), b = reference::dfgTexel(NoV, r, false, 8192, 512);
    worst = std::max({worst, std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1])});
  }
  std::printf("[ measured ] DFG reference: max change when doubling both grids %.2e\n", worst);
  EXPECT_LT(worst, 2e-5);
}

TEST(DfgLut, SmoothHeadOnLimitIsScaleOneBiasZero) {
  // n.v = 1, r = 0: h = n, l = v, F = f0 exactly, so scale = 1 and bias = 0.
  const auto single = reference::dfgTexel(1.0, 0.0, false), multi = reference::dfgTexel(1.0, 0.0, true);
  EXPECT_NEAR(single[0], 1.0, 1e-3);
  EXPECT_NEAR(single[1], 0.0, 1e-3);
  EXPECT_NEAR(multi[0], 0.0, 1e-3);
  EXPECT_NEAR(multi[1], 1.0, 1e-3);
  // The corner texel of a 128 table (n.v = 0.996, r = 0.004) is near that limit.
  const DfgLut &s = lut128(false), &m = lut128(true);
  const size_t corner = 127;  // row 0 (smoothest), last column (n.v nearest 1)
  std::printf("[ measured ] DFG reference at n.v 1, r 0: scale %.9f bias %.3g; 128 corner: scale %.6f bias %.3g, "
              "multiscatter (%.3g, %.6f); kernel %.1f ms (single), %.1f ms (multiscatter), N %d\n",
              single[0], single[1], s.rg[2 * corner], s.rg[2 * corner + 1], m.rg[2 * corner], m.rg[2 * corner + 1],
              s.kernel_ms, m.kernel_ms, s.samples);
  EXPECT_NEAR(s.rg[2 * corner], 1.0, 1e-3);
  EXPECT_NEAR(s.rg[2 * corner + 1], 0.0, 1e-3);
  EXPECT_NEAR(m.rg[2 * corner], 0.0, 1e-3);
  EXPECT_NEAR(m.rg[2 * corner + 1], 1.0, 1e-3);
}

TEST(DfgLut, ValuesAreInRangeAndTheVariantsAgree) {
  const int n = 128;
  const DfgLut &s = lut128(false), &m = lut128(true);
  double worstSum = 0, worstVariant = 0;
  for (size_t t = 0; t < size_t(n) * n; ++t) {
    const float scale = s.rg[2 * t], bias = s.rg[2 * t + 1];
    ASSERT_TRUE(std::isfinite(scale) && std::isfinite(bias)) << t;
    EXPECT_GE(scale, 0.0f) << t;
    EXPECT_GE(bias, 0.0f) << t;
    worstSum = std::max(worstSum, double(scale) + bias);
    // Multiscatter is (bias, scale + bias) of the same sums.
    worstVariant = std::max({worstVariant, std::fabs(double(m.rg[2 * t]) - bias),
                             std::fabs(double(m.rg[2 * t + 1]) - (double(scale) + bias))});
  }
  std::printf("[ measured ] DFG 128: max scale + bias %.6f, variants differ by %.2e\n", worstSum, worstVariant);
  EXPECT_LE(worstSum, 1.0 + 1e-5);  // each visible-normal sample weighs G2 / G1 <= 1
  EXPECT_LT(worstVariant, 1e-5);
}

TEST(DfgLut, TinySizesAreFiniteAndMatchTheReference) {
  for (int n : {1, 2})
    for (bool multiscatter : {false, true}) {
      const DfgLut lut = bakeDfgLut(runtime(), n, multiscatter);
      ASSERT_EQ(lut.rg.size(), size_t(n) * n * 2);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const auto ref = reference::dfgTexel(texelNoV(i, n), texelRoughness(j, n), multiscatter);
          for (int ch = 0; ch < 2; ++ch) {
            const float v = lut.rg[2 * (size_t(j) * n + i) + ch];
            ASSERT_TRUE(std::isfinite(v)) << n;
            EXPECT_GE(v, 0.0f);
            EXPECT_LE(v, 1.0f + 1e-3f);
            EXPECT_NEAR(v, ref[ch], kMaxAbsError) << "size " << n << " texel " << i << "," << j << " channel " << ch;
          }
        }
    }
}

TEST(DfgLut, RejectsSizesOutsideOneTo4096) {
  for (int n : {0, -3, 4097}) {
    try {
      bakeDfgLut(runtime(), n, false);
      ADD_FAILURE() << "size " << n << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(n)), std::string::npos) << e.what();
    }
  }
}

TEST(DfgLut, ExrAndPngReadBack) {
  const fs::path dir = fs::temp_directory_path() / "envbake_dfg_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int n = 32;
  const DfgLut lut = bakeDfgLut(runtime(), n, true);

  OIIO::ImageSpec spec;
  const std::string exr = (dir / "dfg.exr").string();
  writeDfgExr(exr, lut);
  std::vector<float> px = readBack(exr, &spec);
  EXPECT_EQ(spec.width, n);
  EXPECT_EQ(spec.height, n);
  ASSERT_EQ(spec.nchannels, 2);
  EXPECT_EQ(spec.channelnames[0], "R");
  EXPECT_EQ(spec.channelnames[1], "G");
  EXPECT_EQ(spec.format, OIIO::TypeDesc::FLOAT);
  ASSERT_EQ(px.size(), lut.rg.size());
  for (size_t t = 0; t < px.size(); ++t) ASSERT_EQ(px[t], lut.rg[t]) << t;

  const std::string png = (dir / "dfg.png").string();
  writeDfgPng16(png, lut);
  px = readBack(png, &spec);
  EXPECT_EQ(spec.width, n);
  EXPECT_EQ(spec.height, n);
  ASSERT_EQ(spec.nchannels, 3);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT16);
  for (size_t t = 0; t < size_t(n) * n; ++t) {
    for (int ch = 0; ch < 2; ++ch) {
      const double expected = std::lround(std::clamp(double(lut.rg[2 * t + ch]), 0.0, 1.0) * 65535.0);
      ASSERT_EQ(std::lround(px[3 * t + ch] * 65535.0), expected) << t << " " << ch;
    }
    ASSERT_EQ(px[3 * t + 2], 0.0f) << t;
  }

  // Only the two files: no temporary is left beside them.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);

  // A failure names the file.
  const std::string bad = (dir / "missing_folder" / "dfg.exr").string();
  for (auto write : {writeDfgExr, writeDfgPng16}) {
    try {
      write(bad, lut);
      ADD_FAILURE() << "wrote into a missing folder";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}
