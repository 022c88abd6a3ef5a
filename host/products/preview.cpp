#include "products/preview.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/conventions.h"
#include "core/cube_sampling.h"
#include "io/image_writers.h"

namespace envbake {

namespace {

double finiteOrZero(float v) { return std::isfinite(v) ? double(v) : 0.0; }

// ---- exposure ---------------------------------------------------------------------------------------------------

double texelLuminance(const CubeMap& c, int face, int i, int j) {
  const Rgb3 t = cubeTexel(c, face, i, j);
  return std::max(0.0, luminance(t.r, t.g, t.b));
}

// ---- image ------------------------------------------------------------------------------------------------------

void fillBackground(PreviewImage& img) {
  img.rgba.resize(size_t(img.width) * img.height * 4);
  for (size_t p = 0; p < img.rgba.size(); p += 4)
    std::copy(kPreviewBackground.begin(), kPreviewBackground.end(), &img.rgba[p]);
}

void putPixel(PreviewImage& img, int x, int y, Rgb3 linear, double exposure) {
  uint8_t* p = &img.rgba[(size_t(y) * img.width + x) * 4];
  p[0] = toneMapByte(exposure * linear.r);
  p[1] = toneMapByte(exposure * linear.g);
  p[2] = toneMapByte(exposure * linear.b);
  p[3] = 255;
}

// The cube as a lat-long thumbnail filling the tile (docs/conventions.md equirect, texel centres).
void drawLatLong(PreviewImage& img, const PreviewTile& tile, const CubeMap& cube, double exposure) {
  std::vector<double> cosPhi(tile.width), sinPhi(tile.width);
  for (int i = 0; i < tile.width; ++i) {
    const double phi = 2.0 * kPi * (i + 0.5) / tile.width - kPi;
    cosPhi[i] = std::cos(phi);
    sinPhi[i] = std::sin(phi);
  }
  for (int j = 0; j < tile.height; ++j) {
    const double theta = kPi * (j + 0.5) / tile.height, sinTheta = std::sin(theta), cosTheta = std::cos(theta);
    for (int i = 0; i < tile.width; ++i) {
      const Vec3 d{sinTheta * cosPhi[i], cosTheta, sinTheta * sinPhi[i]};
      putPixel(img, tile.x + i, tile.y + j, sampleCube(cube, d), exposure);
    }
  }
}

// ---- spheres ----------------------------------------------------------------------------------------------------

// The two specular levels that bracket a roughness and the weight of the upper one.
struct LevelBlend {
  int lo = 0, hi = 0;
  double t = 0;
};

LevelBlend bracketRoughness(const std::vector<double>& roughness, double r) {
  const int k = int(roughness.size());
  if (k <= 1 || r <= roughness.front()) return {0, 0, 0};
  if (r >= roughness.back()) return {k - 1, k - 1, 0};
  const int hi = int(std::upper_bound(roughness.begin(), roughness.end(), r) - roughness.begin());
  const int lo = hi - 1;
  const double span = roughness[hi] - roughness[lo];
  return {lo, hi, span > 0 ? (r - roughness[lo]) / span : 0.0};
}

struct Material {
  double roughness = 0, f0 = 0, albedo = 0;  // albedo 0: no diffuse
};

struct Shading {
  const std::vector<const CubeMap*>& specular;
  const std::vector<double>& roughness;
  const CubeMap* irradiance;
  const DfgLut* dfg;
};

Rgb3 prefiltered(const Shading& s, const LevelBlend& blend, Vec3 r) {
  if (s.specular.empty()) return {};
  const Rgb3 lo = sampleCube(*s.specular[blend.lo], r);
  if (blend.t == 0) return lo;
  return (1 - blend.t) * lo + blend.t * sampleCube(*s.specular[blend.hi], r);
}

void drawSphere(PreviewImage& img, const PreviewTile& tile, const Shading& s, const Material& m, double exposure) {
  const LevelBlend blend = bracketRoughness(s.roughness, m.roughness);
  for (int py = 0; py < tile.height; ++py) {
    const double y = 1.0 - 2.0 * (py + 0.5) / tile.height;
    for (int px = 0; px < tile.width; ++px) {
      const double x = 2.0 * (px + 0.5) / tile.width - 1.0;
      const double rr = x * x + y * y;
      if (rr > 1.0) continue;
      const Vec3 n{x, y, std::sqrt(1.0 - rr)};
      const double nv = n.z;                       // v = (0, 0, 1)
      const Vec3 refl = 2.0 * nv * n - Vec3(0, 0, 1);  // 2 (n.v) n - v
      const EnvBrdf brdf = envBrdf(s.dfg, nv, m.roughness);
      const double e = m.f0 * brdf.scale + brdf.bias;
      Rgb3 c = e * prefiltered(s, blend, refl);
      if (m.albedo > 0 && s.irradiance) c = c + (m.albedo * (1.0 - e)) * sampleCube(*s.irradiance, n);
      putPixel(img, tile.x + px, tile.y + py, c, exposure);
    }
  }
}

// ---- input checks -----------------------------------------------------------------------------------------------

std::vector<double> levelRoughness(const PreviewInput& in) {
  const size_t k = in.specular.size();
  if (in.specular_roughness.empty()) {
    std::vector<double> r(k, 0.0);
    for (size_t i = 0; i < k; ++i) r[i] = k > 1 ? double(i) / double(k - 1) : 0.0;
    return r;
  }
  if (in.specular_roughness.size() != k)
    throw std::invalid_argument("preview: " + std::to_string(in.specular_roughness.size()) + " roughness values for " +
                                std::to_string(k) + " specular levels");
  for (size_t i = 1; i < k; ++i)
    if (!(in.specular_roughness[i] >= in.specular_roughness[i - 1]))
      throw std::invalid_argument("preview: specular roughness is not ascending at level " + std::to_string(i));
  return in.specular_roughness;
}

void checkCube(const CubeMap* c, const std::string& what) {
  if (!c || c->size <= 0 || c->rgb.size() != size_t(6) * c->size * c->size * 3)
    throw std::invalid_argument("preview: " + what + " is null or empty");
}

void checkInput(const PreviewInput& in) {
  for (size_t k = 0; k < in.specular.size(); ++k) checkCube(in.specular[k], "specular level " + std::to_string(k));
  if (in.irradiance) checkCube(in.irradiance, "the irradiance cube");
  if (in.dfg && (in.dfg->size <= 0 || in.dfg->rg.size() != size_t(in.dfg->size) * in.dfg->size * 2))
    throw std::invalid_argument("preview: the DFG LUT's table does not match its size");
}

}  // namespace

// ---- layout -----------------------------------------------------------------------------------------------------

PreviewLayout previewLayout(int specularLevels, bool hasIrradiance) {
  PreviewLayout l;
  l.width = kPreviewPad + kPreviewThumbsPerRow * (kPreviewThumbWidth + kPreviewPad);
  int y = kPreviewPad;
  if (specularLevels > 0) {
    l.environment = {kPreviewPad, y, kPreviewEnvWidth, kPreviewEnvHeight};
    y += kPreviewEnvHeight + kPreviewPad;
  }
  const int thumbs = std::max(specularLevels - 1, 0) + (hasIrradiance ? 1 : 0);
  for (int t = 0; t < thumbs; ++t) {
    const int col = t % kPreviewThumbsPerRow, row = t / kPreviewThumbsPerRow;
    const PreviewTile tile{kPreviewPad + col * (kPreviewThumbWidth + kPreviewPad),
                           y + row * (kPreviewThumbHeight + kPreviewPad), kPreviewThumbWidth, kPreviewThumbHeight};
    if (t < specularLevels - 1) l.levels.push_back(tile);
    else l.irradiance = tile;
  }
  y += (thumbs + kPreviewThumbsPerRow - 1) / kPreviewThumbsPerRow * (kPreviewThumbHeight + kPreviewPad);
  for (size_t s = 0; s < kPreviewSphereRoughness.size(); ++s) {
    const int x = kPreviewPad + int(s) * (kPreviewSphereSize + kPreviewPad);
    l.metal[s] = {x, y, kPreviewSphereSize, kPreviewSphereSize};
    l.dielectric[s] = {x, y + kPreviewSphereSize + kPreviewPad, kPreviewSphereSize, kPreviewSphereSize};
  }
  l.height = y + 2 * (kPreviewSphereSize + kPreviewPad);
  return l;
}

// ---- exposure ---------------------------------------------------------------------------------------------------

double logAverageLuminance(const CubeMap& c) {
  const int n = c.size;
  if (n <= 0 || c.rgb.size() != size_t(6) * n * n * 3) return 0.0;
  const std::vector<double> w = faceTexelSolidAngles(n);
  double sumW = 0, sumWY = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        sumW += w[size_t(j) * n + i];
        sumWY += w[size_t(j) * n + i] * texelLuminance(c, f, i, j);
      }
  const double mean = sumWY / sumW;
  if (!(mean > 0) || !std::isfinite(mean)) return 0.0;
  const double eps = 1e-4 * mean;
  double sumWLog = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        sumWLog += w[size_t(j) * n + i] * std::log(eps + texelLuminance(c, f, i, j));
  const double avg = std::exp(sumWLog / sumW) - eps;
  return std::isfinite(avg) && avg > 0 ? avg : 0.0;
}

// ---- split-sum DFG ----------------------------------------------------------------------------------------------

EnvBrdf envBrdfApprox(double nv, double roughness) {
  const double cx = -1.0 * roughness + 1.0, cy = -0.0275 * roughness + 0.0425;
  const double cz = -0.572 * roughness + 1.04, cw = 0.022 * roughness - 0.04;
  const double a = std::min(cx * cx, std::exp2(-9.28 * nv)) * cx + cy;
  return {-1.04 * a + cz, 1.04 * a + cw};
}

EnvBrdf envBrdf(const DfgLut* lut, double nv, double roughness) {
  nv = std::clamp(nv, 0.0, 1.0);
  roughness = std::clamp(roughness, 0.0, 1.0);
  if (!lut || lut->size <= 0) return envBrdfApprox(nv, roughness);
  const int n = lut->size;
  // Texel centres at (i + 0.5) / n on both axes; clamp to the outer centres.
  const double x = std::clamp(nv * n - 0.5, 0.0, n - 1.0), y = std::clamp(roughness * n - 0.5, 0.0, n - 1.0);
  const int i0 = int(x), j0 = int(y), i1 = std::min(i0 + 1, n - 1), j1 = std::min(j0 + 1, n - 1);
  const double fx = x - i0, fy = y - j0;
  auto at = [&](int i, int j, int ch) { return finiteOrZero(lut->rg[(size_t(j) * n + i) * 2 + ch]); };
  auto bilinear = [&](int ch) {
    return (1 - fy) * ((1 - fx) * at(i0, j0, ch) + fx * at(i1, j0, ch)) +
           fy * ((1 - fx) * at(i0, j1, ch) + fx * at(i1, j1, ch));
  };
  const double r = bilinear(0), g = bilinear(1);
  if (lut->multiscatter) return {g - r, r};  // (bias, scale + bias)
  return {r, g};
}

// ---- tone mapping -----------------------------------------------------------------------------------------------

double acesFitted(double x) {
  x = std::min(x, 1e4);  // f(x) = 1 from x = 7.25 on; keeps x^2 finite
  return std::clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

double srgbEncode(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

namespace {

double srgbDecode(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }

// round(255 srgbEncode(f)) >= k exactly when f >= threshold[k] = srgbDecode((k - 0.5) / 255), k = 1..255. The
// thresholds are at least 1 / (255 * 12.92) = 3.0e-4 apart (in the linear segment; above it srgbEncode flattens and
// they spread further), so each of 4096 equal buckets of [0, 1] (2.4e-4 wide) holds at most one: the byte is the
// count of thresholds at or below the bucket's lower end plus one comparison, with no pow and no search per channel.
struct ByteTable {
  static constexpr int kBuckets = 4096;
  std::array<double, 257> threshold{};     // threshold[0] = -inf, [256] = +inf
  std::array<uint8_t, kBuckets> below{};  // thresholds <= the bucket's lower end

  ByteTable() {
    threshold[0] = -std::numeric_limits<double>::infinity();
    for (int k = 1; k <= 255; ++k) threshold[k] = srgbDecode((k - 0.5) / 255.0);
    threshold[256] = std::numeric_limits<double>::infinity();
    int k = 0;
    for (int b = 0; b < kBuckets; ++b) {
      while (threshold[k + 1] <= double(b) / kBuckets) ++k;
      below[b] = uint8_t(k);
    }
  }
  uint8_t byteOf(double f) const {  // f in [0, 1]
    const int k = below[std::min(int(f * kBuckets), kBuckets - 1)];
    return uint8_t(k + (f >= threshold[k + 1]));
  }
};

}  // namespace

uint8_t toneMapByte(double exposedLinear) {
  if (!(exposedLinear > 0)) return 0;  // also NaN
  static const ByteTable table;
  return table.byteOf(acesFitted(exposedLinear));
}

// ---- the preview ------------------------------------------------------------------------------------------------

PreviewImage renderPreview(const PreviewInput& in) {
  checkInput(in);
  const std::vector<double> roughness = levelRoughness(in);
  const int levels = int(in.specular.size());
  const PreviewLayout layout = previewLayout(levels, in.irradiance != nullptr);

  PreviewImage img;
  img.width = layout.width;
  img.height = layout.height;
  fillBackground(img);

  const CubeMap* exposureSource = levels > 0 ? in.specular[0] : in.irradiance;
  img.log_average_luminance = exposureSource ? logAverageLuminance(*exposureSource) : 0.0;
  img.exposure = img.log_average_luminance > 0 ? kPreviewKey / img.log_average_luminance : 1.0;
  if (!std::isfinite(img.exposure)) img.exposure = 1.0;

  if (levels > 0) drawLatLong(img, layout.environment, *in.specular[0], img.exposure);
  for (int k = 1; k < levels; ++k) drawLatLong(img, layout.levels[k - 1], *in.specular[k], img.exposure);
  if (in.irradiance) drawLatLong(img, layout.irradiance, *in.irradiance, img.exposure);

  const Shading shading{in.specular, roughness, in.irradiance, in.dfg};
  for (size_t s = 0; s < kPreviewSphereRoughness.size(); ++s) {
    const double r = kPreviewSphereRoughness[s];
    drawSphere(img, layout.metal[s], shading, {r, kPreviewMetalF0, 0.0}, img.exposure);
    drawSphere(img, layout.dielectric[s], shading, {r, kPreviewDielectricF0, kPreviewDielectricAlbedo}, img.exposure);
  }
  return img;
}

void writePreview(const std::string& path, const PreviewImage& img) {
  if (img.width <= 0 || img.height <= 0 || img.rgba.size() != size_t(img.width) * img.height * 4)
    throw std::runtime_error(path + ": preview image of " + std::to_string(img.width) + "x" +
                             std::to_string(img.height) + " holds " + std::to_string(img.rgba.size()) + " bytes");
  writePngRgba8(path, img.width, img.height, img.rgba.data());
}

}  // namespace envbake
