// The job's preview.png: one RGBA8 image an artist glances at to see whether a bake is right.
//
// Layout (previewLayout() computes it; every tile has kPreviewPad pixels of background around it):
//   row 1   the level-0 environment (specular[0]) as a 512 x 256 lat-long thumbnail;
//   row 2   every specular level k >= 1 and then the irradiance cube, each a 128 x 64 lat-long thumbnail, left to
//           right by level, six to a row (more levels wrap onto further rows);
//   row 3   six metal spheres (f0 = 0.95, no diffuse) of perceptual roughness 0, 0.2, ..., 1, 96 x 96 each;
//   row 4   the same six as a dielectric (f0 = 0.04 and a diffuse albedo of 0.8).
// The image is 824 pixels wide (six 128 px tiles and seven pads); for a 6-level chain with irradiance it is
// 824 x 552. A row with nothing to show (no specular, or no level >= 1 and no irradiance) takes no height.
// Everything outside the thumbnails and the sphere discs is the neutral dark background kPreviewBackground.
//
// Thumbnails follow docs/conventions.md: pixel (i, j) of a W x H tile looks along equirectDirection((i + 0.5) / W,
// (j + 0.5) / H), so the centre column looks along +X, three quarters across along +Z, and row 0 is +Y.
//
// Cube lookups (every level at its own face size) are seamless bilinear reads (host/core/cube_sampling.h).
//
// Spheres: an orthographic camera on +Z looking along -Z (v = (0, 0, 1), +X right, +Y up). Pixel centre (x, y) in
// [-1, 1]^2 with x^2 + y^2 <= 1 has normal n = (x, y, sqrt(1 - x^2 - y^2)), and R = reflect(-v, n) = 2 (n.v) n - v.
//   specular = prefiltered(R, r) * (f0 * scale + bias),  (scale, bias) = DFG(n.v, r), bilinear in the LUT;
//   diffuse  = albedo * irradiance(n) * (1 - (f0 * scale + bias))   (dielectric only; as Filament's evaluateIBL:
//              the light the specular lobe reflects is not also diffused; irradiance texels already hold the
//              radiance a white Lambertian surface reflects, so no 1/pi appears);
// prefiltered(R, r) interpolates linearly in roughness between the two levels whose specular_roughness brackets r
// (clamped to the first and last level; one level is used as it is). A multiscatter LUT, which stores
// (bias, scale + bias), is read back as the same scale and bias: the preview shows the single-scatter split sum,
// without Filament's energy compensation. Without a LUT, (scale, bias) is Karis' analytic fit for mobile
// (EnvBRDFApprox, "Physically Based Shading on Mobile", 2014), with perceptual roughness r:
//   c = r (-1, -0.0275, -0.572, 0.022) + (1, 0.0425, 1.04, -0.04),
//   a = min(c.x^2, 2^(-9.28 n.v)) c.x + c.y,  scale = -1.04 a + c.z,  bias = 1.04 a + c.w.
// Sphere edges are not anti-aliased: a pixel is the sphere when its centre is on the disc.
//
// Exposure: key 0.18 over the log-average luminance Yavg of level 0 (specular[0], or the irradiance cube when there
// is no specular chain), a solid-angle weighted geometric mean:
//   eps = 1e-4 * Ymean (Ymean the solid-angle weighted mean luminance),
//   Yavg = exp(sum w log(eps + Y) / sum w) - eps,
// with Y = max(0, luminance) and non-finite texels counted as 0. The epsilon keeps black texels from sending the
// mean to -inf (they pull it down to at most 1e-4 of the mean, not to 0), scales with the map so the result is
// unit-free, and subtracting it again makes a constant map give its own value exactly. A map with Ymean = 0 (black)
// has Yavg = 0, and then the exposure is 1.
//
// Tone mapping of each linear channel c: x = exposure * c, then the ACES fitted curve of Krzysztof Narkowicz
// (2015), f(x) = clamp(x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), 0, 1) (x >= 7.25 gives 1, so very bright
// values just saturate), then the sRGB transfer function, s = 12.92 f for f <= 0.0031308, else
// 1.055 f^(1/2.4) - 0.055, and the byte round(255 s) (read from a table of the 255 values of f where the byte
// steps, so no pow per channel). NaN maps to 0. Alpha is 255 everywhere.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/cube_map.h"
#include "stages/dfg.h"

namespace envbake {

struct PreviewInput {
  std::vector<const CubeMap*> specular;    // level 0..K-1 of the specular chain (may be empty)
  std::vector<double> specular_roughness;  // perceptual roughness of each level, ascending; empty: k / (K - 1)
  const CubeMap* irradiance = nullptr;     // (1/pi) integral L max(0, n.l) dl; may be null
  const DfgLut* dfg = nullptr;             // may be null: then Karis' EnvBRDFApprox
};

struct PreviewImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, row 0 at the top
  double exposure = 0;
  double log_average_luminance = 0;
};

constexpr int kPreviewPad = 8;
constexpr int kPreviewEnvWidth = 512, kPreviewEnvHeight = 256;
constexpr int kPreviewThumbWidth = 128, kPreviewThumbHeight = 64;
constexpr int kPreviewThumbsPerRow = 6;
constexpr int kPreviewSphereSize = 96;
constexpr std::array<double, 6> kPreviewSphereRoughness{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
constexpr double kPreviewMetalF0 = 0.95, kPreviewDielectricF0 = 0.04, kPreviewDielectricAlbedo = 0.8;
constexpr double kPreviewKey = 0.18;
constexpr std::array<uint8_t, 4> kPreviewBackground{40, 40, 40, 255};

struct PreviewTile {
  int x = 0, y = 0, width = 0, height = 0;  // width 0: absent
};
struct PreviewLayout {
  int width = 0, height = 0;
  PreviewTile environment;                // specular level 0
  std::vector<PreviewTile> levels;        // specular levels 1..K-1 (levels[k - 1] is level k)
  PreviewTile irradiance;
  std::array<PreviewTile, 6> metal, dielectric;  // one per kPreviewSphereRoughness
};
PreviewLayout previewLayout(int specularLevels, bool hasIrradiance);

// Yavg above; 0 for a black map or an empty cube.
double logAverageLuminance(const CubeMap& c);

// (scale, bias) of the split sum at (n.v, perceptual roughness): bilinear in the LUT, or EnvBRDFApprox when null.
struct EnvBrdf {
  double scale = 0, bias = 0;
};
EnvBrdf envBrdf(const DfgLut* lut, double nv, double roughness);
EnvBrdf envBrdfApprox(double nv, double roughness);

// Exposed linear value -> sRGB byte: ACES fitted, sRGB, round.
double acesFitted(double x);
double srgbEncode(double linear);
uint8_t toneMapByte(double exposedLinear);

// Throws std::invalid_argument when a specular level is null or empty, the irradiance cube is empty, the roughness
// list does not match the levels or is not ascending, or the DFG LUT's table does not match its size.
PreviewImage renderPreview(const PreviewInput& in);
// Through writePngRgba8 (atomically); throws std::runtime_error naming the file.
void writePreview(const std::string& path, const PreviewImage& img);

}  // namespace envbake
