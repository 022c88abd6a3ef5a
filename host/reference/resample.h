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

#include "equirect_image.h"
#include "reference/specular.h"

namespace envbake::reference {

struct ReferenceCube {
  int size = 0;
  std::vector<double> rgb;   // 6 * size * size * 3, face-major, row 0 at the top
  std::vector<double> area;  // solid angle of source texels credited to each cube texel (checks the splitting)
};

ReferenceCube resampleEquirectToCube(const EquirectImage& src, int faceSize, int maxDepth = 8, int extraDepth = 8);

// The same box filter on a subset of a face-size n cube's texels, for large sizes. The source is split as the bake
// splits it (host/bright_texels.h): texels brighter than 16 x the mean luminance keep 16 x the mean (same colour)
// and give the rest, their excess, to an exact pass. The capped source is point-sampled, s x s stratified points per
// cube texel, each looking up the source texel it falls in (after the image's yaw) and weighted by the solid-angle
// density 1 / (1 + a^2 + b^2)^(3/2): its error is about 1 / (s * 8) of a texel edge's share of a contrast of at
// most 16. Each bright texel's excess is split into 64 x 64 pieces of equal solid angle (equal steps in phi and
// cos theta), each credited whole to the cube texel its centre falls in, and divided by that texel's exact solid
// angle: a sun keeps its energy and its place to a 64th of a source texel.
std::vector<std::array<double, 3>> boxFilteredTexels(const EquirectImage& src, int n, int s,
                                                     const std::vector<TexelId>& texels);

}  // namespace envbake::reference
