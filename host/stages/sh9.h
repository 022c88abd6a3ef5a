// Host driver of kernels/sh9.cl: the SH9 radiance coefficients of the environment, the irradiance (E)
// coefficients A_l L_lm (A0 = pi, A1 = 2 pi / 3, A2 = pi / 4; glTF EXT_lights_image_based's), and their
// reconstruction. host/reference/sh9.cpp is the brute-force reference it is tested against.
#pragma once
#include <array>

#include "core/conventions.h"
#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "gpu/opencl_runtime.h"

namespace envbake {

using Sh9 = std::array<std::array<double, 3>, 9>;  // [basis function][r, g, b], docs/conventions.md order

// The nine basis functions at a unit direction.
std::array<double, 9> sh9Basis(Vec3 d);

Sh9 projectSh9(ClRuntime& cl, const EquirectImage& img, double* kernelMs = nullptr);
// The same over the texels of a cube input (texel centres, exact solid angles), on the host in double: 6 N^2 texels.
Sh9 projectSh9(const CubeMap& cube);

// The band l of each basis function, and A_l: the clamped cosine max(0, n.l) in SH, band by band, so that irradiance
// E_lm = A_l L_lm with
//
//   A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4.
constexpr std::array<int, 9> kSh9Band{0, 1, 1, 1, 2, 2, 2, 2, 2};
constexpr std::array<double, 3> kShCosineBand{kPi, 2.0 * kPi / 3.0, kPi / 4.0};
// A_l of basis function b.
constexpr double sh9CosineFactor(int b) { return kShCosineBand[kSh9Band[b]]; }

// A_l L_lm.
Sh9 irradianceCoefficients(const Sh9& radiance);

// Irradiance texel value (docs/conventions.md: E / pi) reconstructed from E coefficients at unit normal n, with band l
// scaled by window[l].
std::array<double, 3> sh9Irradiance(const Sh9& e, Vec3 n, const std::array<double, 3>& window = {1, 1, 1});

}  // namespace envbake
