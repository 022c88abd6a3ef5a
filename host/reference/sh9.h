// CPU reference of the SH9 projection (kernels/sh9.cl) and of the irradiance cube, brute force over every source
// texel in double precision, straight from docs/conventions.md:
//   L_lm = sum_s L_s Y_lm(d_s) omega_s,
//   irradiance(n) = (1 / pi) sum_s L_s max(0, n . d_s) omega_s,
// d_s the texel centre (turned by the image's yaw), omega_s its exact solid angle. The basis is written out here
// again, not taken from host/stages/sh9.cpp, so the test compares independent code.
#pragma once
#include <array>
#include <vector>

#include "core/equirect_image.h"
#include "reference/specular.h"

namespace envbake::reference {

std::array<std::array<double, 3>, 9> projectSh9(const SourceTexels& src);
// Every texel of a face-size n irradiance cube: 6 * n * n * 3 doubles, face-major, row 0 at the top.
std::vector<double> irradianceCube(const SourceTexels& src, int n);

}  // namespace envbake::reference
