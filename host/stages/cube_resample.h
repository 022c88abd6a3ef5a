// Exact resampling of a cube map to another face size: the input cube is piecewise constant over its texels, and
// each output texel c is the solid-angle-weighted mean of it over c's footprint,
//
//   value(c) = sum over input texels s of L_s * omega(s intersected with c) / omega(c).
//
// A texel is the rectangle [2i/N - 1, 2(i+1)/N - 1] x [2j/N - 1, 2(j+1)/N - 1] of its face's coordinates
// (docs/conventions.md), so s and c intersect only on the same face, in a rectangle whose solid angle is exact
// (faceRectSolidAngle). The edges of both grids, merged, cut a face into cells that each lie in one input and one
// output texel: the sum runs over those cells. Energy is kept for any two sizes, larger or smaller. When the input
// face size is the output's times a power of two this is downsampleCube (host/stages/cube_pyramid.h), the same numbers.
#pragma once
#include "core/cube_map.h"

namespace envbake {

// True when from / to is a power of two (1, 2, 4, ...): the output's texels are unions of whole input texels.
bool cubeTexelsNest(int from, int to);

CubeMap resampleCube(const CubeMap& src, int faceSize);

}  // namespace envbake
