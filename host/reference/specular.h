// CPU reference of the GGX-prefiltered specular levels (kernels/specular.cl), brute force over every source
// texel in double precision, straight from docs/conventions.md:
//
//   value(R) = integral L(l) w(R . l) dl / integral w(R . l) dl
//
// with w the split-sum lobe with n = v = R. Because h = normalize(R + l), (n.h)^2 = (1 + c) / 2 for c = R . l, so
//
//   w(c) = D(h) max(0, c) = alpha^2 / (pi ((1 + c) / 2 (alpha^2 - 1) + 1)^2) * max(0, c),
//
// a function of the angle to R alone. The source is piecewise constant (radiance L_s over texel s, the turned
// equirect image or the cube), so the integrals are exactly
//
//   value(R) = sum_s L_s W_s / sum_s W_s,   W_s = integral over texel s of w(R . l) dl.
//
// W_s is the point rule w(R . d_s) omega_s (d_s the texel's centre direction, omega_s its exact solid angle) where w
// is resolved by the texel, and an integral over the texel's area where it is not: see specular.cpp. The
// denominator is summed over the same W_s, so a constant map gives the constant exactly. alpha = 0 (a mirror) has
// no lobe: the value is the texel R points into. Written for obviousness, not speed: use small sources, or a subset
// of the texels.
#pragma once
#include <array>
#include <vector>

#include "core/conventions.h"
#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "core/luminance_error.h"

namespace envbake::reference {

// The lobe w(c) above; 0 for c <= 0.
double ggxLobe(double c, double alpha);

// Every source texel's direction, solid angle and radiance, computed once per image, and the layout that gives a
// texel's corners: an equirect width x height image turned by yaw_deg (cube_size 0), or a cube of face size
// cube_size (texel t = (face * cube_size + j) * cube_size + i). radius is each texel's angular radius (the largest
// angle from its centre direction to a corner); where it is empty (a hand-made list of points) every texel takes
// the point rule.
struct SourceTexels {
  std::vector<Vec3> dir;
  std::vector<double> omega;
  std::vector<std::array<double, 3>> rgb;
  std::vector<double> radius;
  int width = 0, height = 0;
  double yaw_deg = 0;
  int cube_size = 0;
};
SourceTexels sourceTexels(const EquirectImage& src);
// The texels of a cube input (centre directions, exact solid angles), for maps that came as a cube.
SourceTexels sourceTexels(const CubeMap& cube);

std::array<double, 3> prefilteredRadiance(const SourceTexels& src, Vec3 unitR, double alpha);

struct TexelId {
  int face, i, j;
};
// The reference value of the given texels of a face-size n level (all hardware threads).
std::vector<std::array<double, 3>> prefilteredTexels(const SourceTexels& src, int n, double alpha,
                                                     const std::vector<TexelId>& texels);
// A fixed subset of a face-size n level's texels for comparisons at large sizes: every texel when n <= allBelow,
// else about `subset` texels: per face its 4 corners, a stratified set along each edge and a jittered stratified
// grid of the interior (the same set for a given n).
std::vector<TexelId> texelSubset(int n, size_t subset, int allBelow = 16);
// The subset sizes `envbake verify --texels` takes by default (600) and in the tests (150). A bake records its
// storage's error on exactly these subsets (host/products/storage_error.h).
inline constexpr std::array<int, 2> kVerifySubsets{150, 600};
// Luminance errors of a baked level at the given texels against their reference values (host/core/luminance_error.h:
// relRMSE, and the worst texel relative to max(Y_true, 1% of the mean Y_true)); worst indexes texels.
using TexelErrors = LuminanceError;
TexelErrors compareTexels(const CubeMap& baked, const std::vector<TexelId>& texels,
                          const std::vector<std::array<double, 3>>& truth);
// Every texel of a face-size n level: 6 * n * n * 3 doubles, face-major, row 0 at the top.
std::vector<double> prefilteredLevel(const SourceTexels& src, int n, double alpha);

}  // namespace envbake::reference
