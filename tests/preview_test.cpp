// preview.png (host/products/preview.h): exposure, tone mapping, layout, orientation and robustness, on cubes built here
// (no OpenCL).
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>

#include "core/conventions.h"
#include "products/preview.h"
#include "core/stopwatch.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

namespace {

struct Colour {
  float r = 0, g = 0, b = 0;
};

CubeMap cubeOf(int n, const std::function<Colour(int face, int i, int j)>& f) {
  CubeMap c(n);
  for (int face = 0; face < 6; ++face)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Colour v = f(face, i, j);
        float* t = c.at(face, i, j);
        t[0] = v.r;
        t[1] = v.g;
        t[2] = v.b;
      }
  return c;
}
CubeMap constantCube(int n, Colour v) {
  return cubeOf(n, [&](int, int, int) { return v; });
}

// A chain of K levels of face sizes max(n0 >> k, 1), each made by f.
std::vector<CubeMap> chainOf(int n0, int k, const std::function<Colour(int face, int i, int j, int n)>& f) {
  std::vector<CubeMap> chain;
  for (int l = 0; l < k; ++l) {
    const int n = std::max(n0 >> l, 1);
    chain.push_back(cubeOf(n, [&](int face, int i, int j) { return f(face, i, j, n); }));
  }
  return chain;
}

std::vector<const CubeMap*> pointers(const std::vector<CubeMap>& chain) {
  std::vector<const CubeMap*> p;
  for (const CubeMap& c : chain) p.push_back(&c);
  return p;
}

DfgLut constantLut(int size, float scale, float bias) {
  DfgLut lut;
  lut.size = size;
  lut.rg.resize(size_t(size) * size * 2);
  for (size_t t = 0; t < size_t(size) * size; ++t) {
    lut.rg[2 * t] = scale;
    lut.rg[2 * t + 1] = bias;
  }
  return lut;
}

const uint8_t* pixel(const PreviewImage& img, int x, int y) { return &img.rgba[(size_t(y) * img.width + x) * 4]; }

// Largest |byte - expected| over the RGB of every pixel of the tile (whole tile) or of its disc (sphere; pixels
// near the silhouette are left out, the renderer and the test may round the edge differently).
int maxDeviation(const PreviewImage& img, const PreviewTile& t, int expected, bool disc) {
  int worst = 0;
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      const double sx = 2.0 * (x + 0.5) / t.width - 1.0, sy = 1.0 - 2.0 * (y + 0.5) / t.height;
      if (disc && sx * sx + sy * sy > 0.95) continue;
      const uint8_t* p = pixel(img, t.x + x, t.y + y);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(p[c]) - expected));
    }
  return worst;
}

bool isBackground(const uint8_t* p) {
  return p[0] == kPreviewBackground[0] && p[1] == kPreviewBackground[1] && p[2] == kPreviewBackground[2] &&
         p[3] == kPreviewBackground[3];
}

// Normal and n.v of sphere pixel (x, y) of a tile, as host/products/preview.h defines them.
double sphereNv(const PreviewTile& t, int x, int y) {
  const double sx = 2.0 * (x + 0.5) / t.width - 1.0, sy = 1.0 - 2.0 * (y + 0.5) / t.height;
  return std::sqrt(std::max(0.0, 1.0 - sx * sx - sy * sy));
}

}  // namespace

TEST(Preview, LayoutOfASixLevelChain) {
  const PreviewLayout l = previewLayout(6, true);
  EXPECT_EQ(l.width, 824);
  EXPECT_EQ(l.height, 552);
  EXPECT_EQ(l.environment.width, kPreviewEnvWidth);
  ASSERT_EQ(l.levels.size(), 5u);
  EXPECT_EQ(l.irradiance.x, l.levels[4].x + kPreviewThumbWidth + kPreviewPad);  // after the last level, same row
  EXPECT_EQ(l.irradiance.y, l.levels[0].y);
  EXPECT_LE(l.irradiance.x + l.irradiance.width, l.width);
  EXPECT_EQ(l.dielectric[5].y + l.dielectric[5].height + kPreviewPad, l.height);

  // Eight levels and irradiance wrap onto a second thumbnail row.
  const PreviewLayout w = previewLayout(9, true);
  EXPECT_EQ(w.levels[6].x, w.levels[0].x);
  EXPECT_EQ(w.levels[6].y, w.levels[0].y + kPreviewThumbHeight + kPreviewPad);
  EXPECT_EQ(w.height, l.height + kPreviewThumbHeight + kPreviewPad);
}

TEST(Preview, ToneMappingCurve) {
  EXPECT_EQ(toneMapByte(0), 0);
  EXPECT_EQ(toneMapByte(-1), 0);
  EXPECT_EQ(toneMapByte(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(toneMapByte(std::numeric_limits<double>::infinity()), 255);
  EXPECT_EQ(toneMapByte(7.25), 255);
  EXPECT_EQ(toneMapByte(1e300), 255);
  // ACES fitted at 0.18: 0.18 (0.4518 + 0.03) / (0.18 (0.4374 + 0.59) + 0.14) = 0.26690; sRGB 0.5535 -> 141.
  EXPECT_NEAR(acesFitted(0.18), 0.0867240 / 0.3249320, 1e-9);
  EXPECT_NEAR(srgbEncode(0.5), 1.055 * std::pow(0.5, 1 / 2.4) - 0.055, 1e-12);
  EXPECT_NEAR(srgbEncode(0.5), 0.7354, 1e-4);
  EXPECT_EQ(srgbEncode(0.002), 12.92 * 0.002);
  EXPECT_EQ(toneMapByte(0.18), 141);
  // The byte is round(255 srgbEncode(acesFitted(x))) (the renderer finds it from a threshold table).
  int mismatches = 0;
  for (double x = 1e-6; x < 20; x *= 1.001)
    mismatches += toneMapByte(x) != std::lround(255.0 * srgbEncode(acesFitted(x)));
  EXPECT_EQ(mismatches, 0);
  uint8_t previous = 0;
  for (double x = 1e-4; x < 10; x *= 1.01) {
    EXPECT_GE(toneMapByte(x), previous);
    previous = toneMapByte(x);
  }
}

TEST(Preview, EnvBrdfLookup) {
  // Karis' fit: f0 = 1 at normal incidence and roughness 0 reflects (almost) everything.
  const EnvBrdf smooth = envBrdfApprox(1.0, 0.0);
  EXPECT_NEAR(smooth.scale + smooth.bias, 1.0, 0.01);
  // A LUT whose scale is n.v and bias is roughness at each texel centre: bilinear returns them in the interior.
  DfgLut lut;
  lut.size = 8;
  lut.rg.resize(8 * 8 * 2);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      lut.rg[(j * 8 + i) * 2] = float((i + 0.5) / 8);
      lut.rg[(j * 8 + i) * 2 + 1] = float((j + 0.5) / 8);
    }
  const EnvBrdf b = envBrdf(&lut, 0.3, 0.7);
  EXPECT_NEAR(b.scale, 0.3, 1e-6);
  EXPECT_NEAR(b.bias, 0.7, 1e-6);
  const EnvBrdf edge = envBrdf(&lut, 0.0, 1.0);  // clamped to the outer texel centres
  EXPECT_NEAR(edge.scale, 0.5 / 8, 1e-6);
  EXPECT_NEAR(edge.bias, 7.5 / 8, 1e-6);
  // Multiscatter stores (bias, scale + bias).
  lut.multiscatter = true;
  const EnvBrdf m = envBrdf(&lut, 0.3, 0.7);
  EXPECT_NEAR(m.bias, 0.3, 1e-6);
  EXPECT_NEAR(m.scale, 0.4, 1e-6);
}

TEST(Preview, ConstantMapShowsTheKey) {
  const float L = 3.0f;
  const std::vector<CubeMap> chain = chainOf(32, 6, [&](int, int, int, int) { return Colour{L, L, L}; });
  const CubeMap irr = constantCube(8, {L, L, L});
  const double scale = 0.7, bias = 0.1;
  const DfgLut lut = constantLut(4, float(scale), float(bias));
  const PreviewImage img = renderPreview({pointers(chain), {}, &irr, &lut});
  const PreviewLayout l = previewLayout(6, true);
  ASSERT_EQ(img.width, l.width);
  ASSERT_EQ(img.height, l.height);
  EXPECT_NEAR(img.log_average_luminance, L, 1e-6 * L);
  EXPECT_NEAR(img.exposure, kPreviewKey / L, 1e-9);

  const int key = toneMapByte(kPreviewKey);
  EXPECT_LE(maxDeviation(img, l.environment, key, false), 1);
  for (const PreviewTile& t : l.levels) EXPECT_LE(maxDeviation(img, t, key, false), 1);
  EXPECT_LE(maxDeviation(img, l.irradiance, key, false), 1);

  const double metalE = kPreviewMetalF0 * scale + bias;
  const double dielE = kPreviewDielectricF0 * scale + bias;
  const int metal = toneMapByte(img.exposure * L * metalE);
  const int diel = toneMapByte(img.exposure * L * (dielE + kPreviewDielectricAlbedo * (1 - dielE)));
  for (size_t s = 0; s < l.metal.size(); ++s) {
    EXPECT_LE(maxDeviation(img, l.metal[s], metal, true), 1) << "metal sphere " << s;
    EXPECT_LE(maxDeviation(img, l.dielectric[s], diel, true), 1) << "dielectric sphere " << s;
    // The tile's corners are background.
    EXPECT_TRUE(isBackground(pixel(img, l.metal[s].x, l.metal[s].y)));
  }
  std::cout << "[ measured ] constant map: key byte " << key << ", metal byte " << metal << ", dielectric byte "
            << diel << "\n";
}

TEST(Preview, ConstantMapWithTheAnalyticDfg) {
  const float L = 0.25f;
  const std::vector<CubeMap> chain = chainOf(16, 6, [&](int, int, int, int) { return Colour{L, L, L}; });
  const CubeMap irr = constantCube(4, {L, L, L});
  const PreviewImage img = renderPreview({pointers(chain), {}, &irr, nullptr});
  const PreviewLayout l = previewLayout(6, true);
  int worst = 0;
  for (size_t s = 0; s < l.metal.size(); ++s) {
    const double r = kPreviewSphereRoughness[s];
    for (const bool metal : {true, false}) {
      const PreviewTile& t = metal ? l.metal[s] : l.dielectric[s];
      for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x) {
          const double sx = 2.0 * (x + 0.5) / t.width - 1.0, sy = 1.0 - 2.0 * (y + 0.5) / t.height;
          if (sx * sx + sy * sy > 0.95) continue;
          const EnvBrdf b = envBrdfApprox(sphereNv(t, x, y), r);
          const double f0 = metal ? kPreviewMetalF0 : kPreviewDielectricF0;
          const double e = f0 * b.scale + b.bias;
          const double c = metal ? L * e : L * (e + kPreviewDielectricAlbedo * (1 - e));
          worst = std::max(worst, std::abs(int(pixel(img, t.x + x, t.y + y)[1]) - int(toneMapByte(img.exposure * c))));
        }
    }
  }
  EXPECT_LE(worst, 1);
}

TEST(Preview, RoughnessBetweenLevelsIsInterpolated) {
  // Two levels, roughness 0 and 1, holding 1 and 3: the sphere of roughness 0.4 sees 1.8.
  const std::vector<CubeMap> chain{constantCube(8, {1, 1, 1}), constantCube(4, {3, 3, 3})};
  const DfgLut lut = constantLut(2, 1.0f, 0.0f);  // specular = f0 * prefiltered
  const PreviewImage img = renderPreview({pointers(chain), {0.0, 1.0}, nullptr, &lut});
  const PreviewLayout l = previewLayout(2, false);
  EXPECT_NEAR(img.exposure, kPreviewKey, 1e-9);
  EXPECT_LE(maxDeviation(img, l.metal[2], toneMapByte(kPreviewKey * 1.8 * kPreviewMetalF0), true), 1);
  EXPECT_LE(maxDeviation(img, l.metal[0], toneMapByte(kPreviewKey * 1.0 * kPreviewMetalF0), true), 1);
  EXPECT_LE(maxDeviation(img, l.metal[5], toneMapByte(kPreviewKey * 3.0 * kPreviewMetalF0), true), 1);
  // No irradiance: the dielectric is specular only.
  EXPECT_LE(maxDeviation(img, l.dielectric[2], toneMapByte(kPreviewKey * 1.8 * kPreviewDielectricF0), true), 1);
  EXPECT_LE(maxDeviation(img, l.levels[0], toneMapByte(kPreviewKey * 3.0), false), 1);
}

TEST(Preview, BlackMapGivesABlackPreview) {
  const std::vector<CubeMap> chain = chainOf(16, 6, [](int, int, int, int) { return Colour{}; });
  const CubeMap irr = constantCube(4, {});
  for (const bool withLut : {false, true}) {
    const DfgLut lut = constantLut(4, 0.9f, 0.05f);
    const PreviewImage img = renderPreview({pointers(chain), {}, &irr, withLut ? &lut : nullptr});
    EXPECT_EQ(img.exposure, 1.0);
    EXPECT_EQ(img.log_average_luminance, 0.0);
    const PreviewLayout l = previewLayout(6, true);
    ASSERT_EQ(img.rgba.size(), size_t(l.width) * l.height * 4);
    size_t black = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const uint8_t* p = pixel(img, x, y);
        const bool zero = p[0] == 0 && p[1] == 0 && p[2] == 0 && p[3] == 255;
        ASSERT_TRUE(zero || isBackground(p)) << "pixel " << x << ", " << y;
        black += zero;
      }
    EXPECT_EQ(maxDeviation(img, l.environment, 0, false), 0);
    EXPECT_EQ(maxDeviation(img, l.irradiance, 0, false), 0);
    EXPECT_EQ(maxDeviation(img, l.metal[3], 0, true), 0);
    EXPECT_GT(black, size_t(kPreviewEnvWidth * kPreviewEnvHeight));
  }
}

TEST(Preview, IrradianceOnly) {
  const CubeMap irr = constantCube(4, {0.5f, 0.5f, 0.5f});
  const PreviewImage img = renderPreview({{}, {}, &irr, nullptr});
  const PreviewLayout l = previewLayout(0, true);
  EXPECT_EQ(l.environment.width, 0);
  EXPECT_EQ(img.height, l.height);
  EXPECT_NEAR(img.exposure, kPreviewKey / 0.5, 1e-9);
  EXPECT_LE(maxDeviation(img, l.irradiance, toneMapByte(kPreviewKey), false), 1);
  EXPECT_LE(maxDeviation(img, l.metal[0], 0, true), 0);  // no specular: the metal is black
  // Nothing at all: spheres on the background, exposure 1.
  const PreviewImage none = renderPreview({});
  EXPECT_EQ(none.exposure, 1.0);
  EXPECT_EQ(none.height, previewLayout(0, false).height);
}

TEST(Preview, LogAverageIsWeightedBySolidAngle) {
  // log Y = 3 y^4: the sphere mean of y^4 is 1/5, so Yavg = e^0.6 = 1.822 (a plain texel mean would give 1.717).
  const CubeMap c = cubeOf(32, [](int face, int i, int j) {
    const Vec3 d = glm::normalize(cubeDirection(face, texelCoord(i, 32), texelCoord(j, 32)));
    const float y = float(std::exp(3 * std::pow(d.y, 4)));
    return Colour{y, y, y};
  });
  EXPECT_NEAR(logAverageLuminance(c), std::exp(0.6), 2e-3);
  // Black texels count as 1e-4 of the mean, not as -inf: half the sphere black gives sqrt(1e-4 mean * mean) - eps.
  const CubeMap half = cubeOf(16, [](int face, int, int) {
    return face == PX || face == PY || face == PZ ? Colour{1, 1, 1} : Colour{};
  });
  const double mean = 0.5, eps = 1e-4 * mean;
  EXPECT_NEAR(logAverageLuminance(half), std::sqrt(eps * (1 + eps)) - eps, 1e-6);
  EXPECT_EQ(logAverageLuminance(CubeMap(4)), 0.0);
}

TEST(Preview, BadInputIsRefused) {
  const CubeMap c = constantCube(2, {1, 1, 1});
  EXPECT_THROW(renderPreview({{&c, &c}, {0.0}, nullptr, nullptr}), std::invalid_argument);
  EXPECT_THROW(renderPreview({{&c, &c}, {1.0, 0.0}, nullptr, nullptr}), std::invalid_argument);
  EXPECT_THROW(renderPreview({{&c, nullptr}, {}, nullptr, nullptr}), std::invalid_argument);
  const CubeMap empty;
  EXPECT_THROW(renderPreview({{}, {}, &empty, nullptr}), std::invalid_argument);
}

TEST(Preview, BrightAndNonFiniteTexels) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  // A grey cube, one 1e6 texel at the centre of +Y, the four centre texels of +Z NaN and of -Z +Inf, and a -Inf
  // texel on -X; the same pattern at every level.
  auto pattern = [&](int face, int i, int j, int n) {
    const bool centre = (i == n / 2 || i == n / 2 - 1) && (j == n / 2 || j == n / 2 - 1);
    if (face == PY && i == n / 2 && j == n / 2) return Colour{1e6f, 1e6f, 1e6f};
    if (face == PZ && centre) return Colour{nan, nan, nan};
    if (face == NZ && centre) return Colour{inf, inf, inf};
    if (face == NX && i == 0 && j == 0) return Colour{-inf, 0.5f, nan};
    return Colour{0.5f, 0.5f, 0.5f};
  };
  const std::vector<CubeMap> chain = chainOf(16, 6, pattern);
  const CubeMap irr = cubeOf(8, [&](int f, int i, int j) { return pattern(f, i, j, 8); });
  DfgLut lut = constantLut(4, 0.8f, 0.1f);
  lut.rg[6] = nan;
  const PreviewInput in{pointers(chain), {}, &irr, &lut};
  const PreviewImage a = renderPreview(in), b = renderPreview(in);
  const PreviewLayout l = previewLayout(6, true);
  ASSERT_EQ(a.width, l.width);
  ASSERT_EQ(a.height, l.height);
  ASSERT_EQ(a.rgba.size(), size_t(l.width) * l.height * 4);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_TRUE(std::isfinite(a.exposure) && a.exposure > 0);
  EXPECT_TRUE(std::isfinite(a.log_average_luminance) && a.log_average_luminance > 0);
  for (size_t p = 3; p < a.rgba.size(); p += 4) ASSERT_EQ(a.rgba[p], 255);

  const PreviewTile& env = l.environment;
  // The bright texel saturates the top rows (+Y); NaN (+Z, u = 0.75) and Inf (-Z, u = 0.25) read as 0.
  EXPECT_EQ(pixel(a, env.x + env.width / 2, env.y)[0], 255);
  const uint8_t* pz = pixel(a, env.x + 3 * env.width / 4, env.y + env.height / 2);
  const uint8_t* nz = pixel(a, env.x + env.width / 4, env.y + env.height / 2);
  EXPECT_EQ(pz[0] + pz[1] + pz[2], 0);
  EXPECT_EQ(nz[0] + nz[1] + nz[2], 0);
  // Away from them the grey shows, at 0.5 times the exposure.
  const uint8_t* px = pixel(a, env.x + env.width / 2, env.y + env.height / 2);
  EXPECT_NEAR(px[1], toneMapByte(a.exposure * 0.5), 1);
  std::cout << "[ measured ] bright/non-finite map: log-average " << a.log_average_luminance << ", exposure "
            << a.exposure << "\n";
}

TEST(Preview, LatLongOrientation) {
  // +X red, +Z green, +Y blue, the rest dark.
  const CubeMap c = cubeOf(32, [](int face, int, int) {
    if (face == PX) return Colour{1, 0, 0};
    if (face == PZ) return Colour{0, 1, 0};
    if (face == PY) return Colour{0, 0, 1};
    return Colour{0.02f, 0.02f, 0.02f};
  });
  const PreviewImage img = renderPreview({{&c}, {}, nullptr, nullptr});
  const PreviewLayout layout = previewLayout(1, false);
  const PreviewTile& env = layout.environment;
  auto centroid = [&](int channel, double& cx, double& cy) {
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < env.height; ++y)
      for (int x = 0; x < env.width; ++x) {
        // The face's own channel is above 128 on it and in the half texel it blends across each edge; elsewhere
        // it is the dark 0.02 (about 60).
        if (pixel(img, env.x + x, env.y + y)[channel] > 128) sx += x + 0.5, sy += y + 0.5, n += 1;
      }
    ASSERT_GT(n, 0);
    cx = sx / n;
    cy = sy / n;
  };
  double rx = 0, ry = 0, gx = 0, gy = 0, bx = 0, by = 0;
  centroid(0, rx, ry);
  centroid(1, gx, gy);
  centroid(2, bx, by);
  EXPECT_NEAR(rx, env.width / 2.0, 3);
  EXPECT_NEAR(ry, env.height / 2.0, 3);
  EXPECT_NEAR(gx, 0.75 * env.width, 3);
  EXPECT_NEAR(gy, env.height / 2.0, 3);
  EXPECT_LT(by, 0.25 * env.height);  // +Y at the top
  // The mirror sphere's centre reflects +Z (back toward the camera on +Z): green.
  const PreviewTile& m = layout.metal[0];
  const uint8_t* centre = pixel(img, m.x + m.width / 2, m.y + m.height / 2);
  EXPECT_GT(centre[1], centre[0] + 50);
  std::cout << "[ measured ] red centroid (" << rx << ", " << ry << ") in a " << env.width << " x " << env.height
            << " thumbnail; green (" << gx << ", " << gy << ")\n";
}

TEST(Preview, WritesThePng) {
  const std::vector<CubeMap> chain = chainOf(8, 4, [](int face, int, int, int) {
    return Colour{0.1f * float(face + 1), 0.5f, 0.2f};
  });
  const PreviewImage img = renderPreview({pointers(chain), {}, nullptr, nullptr});
  const std::string path = (scratchFolder("preview") / "preview.png").string();
  writePreview(path, img);
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, img.width);
  EXPECT_EQ(spec.height, img.height);
  ASSERT_EQ(spec.nchannels, 4);
  std::vector<uint8_t> back(img.rgba.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, back.data()));
  EXPECT_EQ(back, img.rgba);
  EXPECT_THROW(writePreview(path, PreviewImage{}), std::runtime_error);
}

TEST(Preview, RenderTime) {
  // A 256 cube with 6 levels (256 ... 8), a 32 irradiance cube and a 128 LUT: a smooth sky and a sun.
  const Vec3 sun = glm::normalize(Vec3(0.3, 0.8, 0.5));
  auto sky = [&](int face, int i, int j, int n) {
    const Vec3 d = glm::normalize(cubeDirection(face, texelCoord(i, n), texelCoord(j, n)));
    const double s = std::pow(std::max(0.0, glm::dot(d, sun)), 200.0) * 1e4;
    const float up = float(std::max(0.0, d.y));
    return Colour{float(0.2 + 0.3 * up + s), float(0.3 + 0.4 * up + s), float(0.5 + 0.6 * up + s)};
  };
  const std::vector<CubeMap> chain = chainOf(256, 6, sky);
  const CubeMap irr = cubeOf(32, [&](int f, int i, int j) { return sky(f, i, j, 32); });
  DfgLut lut = constantLut(128, 0.8f, 0.05f);
  for (int j = 0; j < 128; ++j)
    for (int i = 0; i < 128; ++i) lut.rg[(j * 128 + i) * 2] = float(0.5 + 0.5 * (i + 0.5) / 128);
  const PreviewInput in{pointers(chain), {}, &irr, &lut};
  double best = 1e30;
  PreviewImage img;
  for (int run = 0; run < 3; ++run) {
    const Stopwatch sw;
    img = renderPreview(in);
    best = std::min(best, sw.ms());
  }
  EXPECT_EQ(img.width, 824);
  EXPECT_EQ(img.height, 552);
  const Stopwatch sw;
  const double lavg = logAverageLuminance(chain[0]);
  const double exposureMs = sw.ms();
  EXPECT_EQ(lavg, img.log_average_luminance);
  std::cout << "[ measured ] of which logAverageLuminance over the 256 cube: " << exposureMs << " ms\n";
  const std::string path = (scratchFolder("preview_sky") / "preview.png").string();
  writePreview(path, img);  // to look at
  std::cout << "[ measured ] renderPreview, 256 cube, 6 levels, 32 irradiance, 128 LUT: " << best
            << " ms (best of 3, one core), " << img.width << " x " << img.height << ", written to " << path
            << "\n";
}
