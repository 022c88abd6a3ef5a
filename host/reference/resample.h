// CPU reference of the level-0 cube (kernels/resample.cl): the equirect source, piecewise constant over its
// texels, integrated over each cube texel's footprint in double precision, brute force over every source texel.
//
//   value(c) = (1 / omega_c) * sum over source texels s of L_s * area(s intersected with c)
//
// The area of s inside c is found by splitting s in (phi, cos theta), where the solid angle of a rectangle is
// simply d phi * d cos theta, until the four corners of a piece lie in one cube texel (the piece goes there
// whole) or the piece is maxDepth splits deep (it goes to the texel of its centre). A piece's area error shrinks
// about in half per split, and its radiance error is that times its luminance, so texels brighter than the mean
// are split log2(Y / mean) levels deeper (at most extraDepth more): a sun's error costs no more radiance than a
// dim texel's. Written for obviousness, not speed: use it on small sizes.
#pragma once
#include <vector>

#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "reference/specular.h"

namespace envbake::reference {

struct ReferenceCube {
  int size = 0;
  std::vector<double> rgb;   // 6 * size * size * 3, face-major, row 0 at the top
  std::vector<double> area;  // solid angle of source texels credited to each cube texel (checks the splitting)
};

ReferenceCube resampleEquirectToCube(const EquirectImage& src, int faceSize, int maxDepth = 8, int extraDepth = 8);

// The same box filter on a subset of a face-size n cube's texels, for large sizes, by the same splitting restricted
// to each listed texel c: the source texels its boundary reaches (the rows and the arc of columns that points along
// its four edges fall in, one more on every side) are split in (phi, cos theta) until a piece's four corners agree
// on whether they lie in c, or the piece is maxDepth (plus log2(Y / mean), at most extraDepth, for bright texels)
// splits deep; value(c) = sum L_s area(s in c) / sum area(s in c). A constant map gives the constant exactly.
std::vector<std::array<double, 3>> boxFilteredTexels(const EquirectImage& src, int n,
                                                     const std::vector<TexelId>& texels, int maxDepth = 8,
                                                     int extraDepth = 8);

// The box filter of a cube input to face size n on the listed texels: the input is piecewise constant over its
// texels, and value(c) = sum L_s omega(s intersected with c) / sum omega(s intersected with c), summed over the
// input texels s of c's face whose rectangle meets c's (face coordinates, exact rectangle solid angles).
std::vector<std::array<double, 3>> boxFilteredTexels(const CubeMap& src, int n, const std::vector<TexelId>& texels);

}  // namespace envbake::reference
