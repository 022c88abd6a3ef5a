// Babylon.js .env writer; the format, its sources and the conversions are in babylon_env.h.
#include "io/babylon_env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/parallel_for.h"
#include "io/atomic_file.h"
#include "io/cube_orientation.h"
#include "io/gltf_light.h"
#include "io/png_codec.h"
#include "io/ldr_encoding.h"

namespace envbake {

namespace {

constexpr std::array<uint8_t, 8> kMagic{0x86, 0x16, 0x87, 0x96, 0xf6, 0xd6, 0x96, 0x36};

// updateFromHarmonics' constants.
constexpr double kBand1 = 1.02333, kH00 = 0.886277, kH20xy = 0.247708, kH22 = 0.429043, kH20z = 0.495417,
                 kBand2 = 0.858086;

enum Term { X, Y, Z, XX, YY, ZZ, YZ, ZX, XY };

bool powerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }
int log2Exact(int n) {
  int k = 0;
  while ((1 << k) < n) ++k;
  return k;
}

// E in Babylon's basis and left-handed frame, / pi: the harmonics H its loader hands to FromHarmonics.
Sh9 babylonHarmonics(const Sh9& e) {
  Sh9 h = toBabylonShSigns(mirrorShX(e));
  for (auto& rgb : h)
    for (double& v : rgb) v /= kPi;
  return h;
}

// The next level down: each texel the mean of the 2 x 2 texels it covers.
CubeMap halve(const CubeMap& c) {
  CubeMap out(c.size / 2);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < out.size; ++j)
      for (int i = 0; i < out.size; ++i)
        for (int ch = 0; ch < 3; ++ch)
          out.at(f, i, j)[ch] = 0.25f * (c.at(f, 2 * i, 2 * j)[ch] + c.at(f, 2 * i + 1, 2 * j)[ch] +
                                         c.at(f, 2 * i, 2 * j + 1)[ch] + c.at(f, 2 * i + 1, 2 * j + 1)[ch]);
  return out;
}

void requireChain(const std::vector<const CubeMap*>& levels, double lodGenerationScale) {
  if (levels.empty() || !levels[0]) throw std::invalid_argument("encodeBabylonEnv: no specular levels");
  const int n0 = levels[0]->size;
  if (!powerOfTwo(n0))
    throw std::invalid_argument("encodeBabylonEnv: face size " + std::to_string(n0) +
                                " is not a power of two (Babylon.js requires one)");
  if (int(levels.size()) > log2Exact(n0) + 1)
    throw std::invalid_argument("encodeBabylonEnv: more levels than a " + std::to_string(n0) + " mip chain holds");
  for (size_t k = 0; k < levels.size(); ++k)
    if (!levels[k] || levels[k]->size != std::max(n0 >> k, 1))
      throw std::invalid_argument("encodeBabylonEnv: level " + std::to_string(k) + " is not " +
                                  std::to_string(std::max(n0 >> k, 1)) + " texels square");
  if (!std::isfinite(lodGenerationScale) || lodGenerationScale <= 0)
    throw std::invalid_argument("encodeBabylonEnv: lodGenerationScale must be finite and > 0");
}

// Every level's six PNGs, the given levels then the completion to 1 x 1.
std::vector<Bytes> chainImages(const std::vector<const CubeMap*>& levels, size_t* clipped) {
  std::vector<Bytes> images;
  auto addLevel = [&](const CubeMap& c, size_t k) {
    for (Bytes& png : babylonRgbdPngs(c, "Babylon .env level " + std::to_string(k), clipped))
      images.push_back(std::move(png));
  };
  for (size_t k = 0; k < levels.size(); ++k) addLevel(*levels[k], k);
  CubeMap tail = *levels.back();
  for (size_t k = levels.size(); tail.size > 1; ++k) {
    tail = halve(tail);
    addLevel(tail, k);
  }
  return images;
}

nlohmann::ordered_json manifest(int n0, const Sh9& irradianceE, double lodGenerationScale,
                                const std::vector<Bytes>& images) {
  nlohmann::ordered_json j;
  j["version"] = 1;
  j["width"] = n0;
  j["imageType"] = "image/png";
  const BabylonPolynomial p = babylonPolynomial(irradianceE);
  for (int t = 0; t < 9; ++t) j["irradiance"][kBabylonPolynomialKeys[t]] = {p[t][0], p[t][1], p[t][2]};
  nlohmann::ordered_json mipmaps = nlohmann::ordered_json::array();
  size_t position = 0;
  for (const Bytes& png : images) {
    mipmaps.push_back({{"length", png.size()}, {"position", position}});
    position += png.size();
  }
  j["specular"]["mipmaps"] = std::move(mipmaps);
  j["specular"]["lodGenerationScale"] = lodGenerationScale;
  return j;
}

}  // namespace

BabylonPolynomial babylonPolynomial(const Sh9& irradianceE) {
  const Sh9 h = babylonHarmonics(irradianceE);
  BabylonPolynomial p{};
  for (int c = 0; c < 3; ++c) {
    p[X][c] = -kBand1 * h[3][c] / kPi;
    p[Y][c] = -kBand1 * h[1][c] / kPi;
    p[Z][c] = kBand1 * h[2][c] / kPi;
    p[XX][c] = (kH00 * h[0][c] - kH20xy * h[6][c] + kH22 * h[8][c]) / kPi;
    p[YY][c] = (kH00 * h[0][c] - kH20xy * h[6][c] - kH22 * h[8][c]) / kPi;
    p[ZZ][c] = (kH00 * h[0][c] + kH20z * h[6][c]) / kPi;
    p[YZ][c] = -kBand2 * h[5][c] / kPi;
    p[ZX][c] = -kBand2 * h[7][c] / kPi;
    p[XY][c] = kBand2 * h[4][c] / kPi;
  }
  return p;
}

Sh9 irradianceFromBabylonPolynomial(const BabylonPolynomial& p) {
  Sh9 h{};
  for (int c = 0; c < 3; ++c) {
    h[3][c] = -p[X][c] * kPi / kBand1;
    h[1][c] = -p[Y][c] * kPi / kBand1;
    h[2][c] = p[Z][c] * kPi / kBand1;
    h[8][c] = (p[XX][c] - p[YY][c]) * kPi / (2 * kH22);
    const double s = (p[XX][c] + p[YY][c]) * kPi / 2, t = p[ZZ][c] * kPi;  // kH00 H00 - kH20xy H20, kH00 H00 + kH20z H20
    h[6][c] = (t - s) / (kH20z + kH20xy);
    h[0][c] = (s + kH20xy * h[6][c]) / kH00;
    h[5][c] = -p[YZ][c] * kPi / kBand2;
    h[7][c] = -p[ZX][c] * kPi / kBand2;
    h[4][c] = p[XY][c] * kPi / kBand2;
  }
  for (auto& rgb : h)
    for (double& v : rgb) v *= kPi;
  return mirrorShX(toBabylonShSigns(h));
}

std::vector<Bytes> babylonRgbdPngs(const CubeMap& level, const std::string& what, size_t* clippedTexels) {
  const CubeMap b = toBabylonLeftHanded(level);
  const LdrPreset preset = ldrPreset(PngPreset::Babylon);
  const size_t texels = size_t(b.size) * b.size;
  // The six faces are encoded on every hardware thread.
  std::vector<Bytes> pngs(6);
  std::vector<size_t> clipped(6, 0);
  parallelFor(6, [&](size_t f) {
    const LdrEncoded enc = encodeLdr(b.at(int(f), 0, 0), texels, preset);
    clipped[f] = enc.clipped_texels;
    // D is a divider, not coverage: the PNG keeps alpha unassociated.
    pngs[f] = encodePng(what + " face " + std::to_string(f), b.size, b.size, 4, 8, enc.rgba.data());
  });
  if (clippedTexels)
    for (size_t c : clipped) *clippedTexels += c;
  return pngs;
}

Bytes encodeBabylonEnv(const std::vector<const CubeMap*>& levels, const Sh9& irradianceE, double lodGenerationScale,
                       size_t* clippedTexels) {
  requireChain(levels, lodGenerationScale);
  for (const auto& rgb : irradianceE)
    for (double v : rgb)
      if (!std::isfinite(v)) throw std::invalid_argument("encodeBabylonEnv: non-finite irradiance coefficient");
  const std::vector<Bytes> images = chainImages(levels, clippedTexels);
  const std::string json = manifest(levels[0]->size, irradianceE, lodGenerationScale, images).dump();
  Bytes out(kMagic.begin(), kMagic.end());
  out.insert(out.end(), json.begin(), json.end());
  out.push_back(0);
  for (const Bytes& png : images) out.insert(out.end(), png.begin(), png.end());
  return out;
}

void writeBabylonEnv(const std::string& path, const std::vector<const CubeMap*>& levels, const Sh9& irradianceE,
                     double lodGenerationScale, size_t* clippedTexels) {
  const Bytes bytes = encodeBabylonEnv(levels, irradianceE, lodGenerationScale, clippedTexels);
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace envbake
