// The window quadrature of a specular level (kernels/specular.cl specular_window): its rings, and for each 8 x 8 tile
// of output texels the pyramid texels each ring reads.
//
// The full quadrature (specular_quadrature) weights every texel of one pyramid level: 6 np^2 terms per output texel,
// although a narrow lobe's weight is almost all within a few texels of R. The window keeps that level's texels only
// near R and reads ever coarser levels farther out, where the lobe changes slowly:
//
//   ring 0 reads level np_0 = np (the level the rule chose) where the angle from R is below beta theta_1;
//   ring i reads level np_i = np >> i between theta_i and beta theta_{i+1},
//   theta_i = max(kWindowTexels * 2 / np_i, kWindowLobes * alpha * 2^(i-1)),
//   the last ring (np_i = kWindowCoarsest, or where theta_i passes pi) everything beyond theta_i.
//
// Each ring's weight is w (s_{i+1} - s_i), s_i(c) the ramp from 0 at cos(beta theta_i) to 1 at cos(theta_i), linear in
// c = R.l (s_0 = 0, the last ring's outer s = 1), so the rings add up to the lobe exactly and no texel is counted
// twice or missed. A ring's texels (2 / np_i wide at a face's centre) stay within 1 / kWindowTexels of their distance
// from R, and the finest level holds the lobe out to kWindowLobes alpha, where a wide lobe still has most of its
// weight. The cost per output texel is a few hundred terms per ring, not 6 np^2 (docs/performance.md).
#pragma once
#include <CL/opencl.hpp>
#include <vector>

#include "core/conventions.h"

namespace envbake {

constexpr double kWindowTexels = 3.0, kWindowBand = 1.25, kWindowLobes = 4.5;
constexpr int kWindowCoarsest = 8;

struct WindowRing {
  int face_size;        // the pyramid level it reads
  double inner, outer;  // it carries weight between these angles from R (0 and infinity at the ends)
  double band_lo_in, band_hi_in, band_lo_out, band_hi_out;  // cosines where s_i and s_{i+1} are 0 and 1
};
// The window sums bright texels as points (kernels/specular.cl specular_window): right where the lobe resolves each of
// them, alpha >= 4 rho (rho the largest bright texel's angular half-diagonal, bright_sum's own test).
inline bool windowResolvesBrightTexels(double alpha, double maxRho) { return alpha >= 4 * maxRho; }

// The rings for a window whose finest level is np (a power of two).
std::vector<WindowRing> windowRings(int np, double alpha);
// About how many texels each output texel of an n face sums (windowLists' mean_terms, within a few percent): each ring's
// band, widened by a tile's reach at a face's centre, over the ring level's mean texel solid angle.
double windowTerms(int np, int n, double alpha);

// One pyramid level's texels as kernels/specular.cl reads them: 7 planes of `count` floats (direction x, y, z,
// solid angle, r, g, b), the quadrature table of host/stages/specular.cpp.
struct WindowLevel {
  int face_size = 0, count = 0;
  std::vector<float> planes;
};

struct WindowLists {
  int stride = 0;  // the planes' length: every ring's texels, one level after another
  // Per face f, 7 planes of stride floats: entry k is the texel that the rotation taking face 0 onto face f takes
  // texel k to, so that face 0's lists serve every face.
  std::vector<float> texels;
  std::vector<cl_int> entries;   // face 0's tiles' texel indices, by tile, then ring
  std::vector<cl_int> first;     // tiles of a face * rings + 1 offsets into entries
  std::vector<cl_float4> bands;  // per ring: s_i's and s_{i+1}'s ramps (slope, offset)
  // Per tile of face 0 (the same on every face): a bright texel l adds to some texel of the tile only if
  // dot(centre, l) > horizon, -sin of the angle from the tile's centre to its farthest texel centre.
  std::vector<cl_float> horizon;
  double mean_terms = 0;         // entries per tile: the terms each output texel sums
};
// levels[i] is ring i's level. n: the output face size, a multiple of 8.
WindowLists windowLists(const std::vector<WindowRing>& rings, const std::vector<WindowLevel>& levels, int n);

}  // namespace envbake
