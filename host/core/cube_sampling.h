// A cube map read at a direction the way GPUs filter cube maps: bilinear on the face the direction falls on, at the
// cube's own face size, texel coordinates s = (a + 1) N / 2 - 0.5, t = (b + 1) N / 2 - 0.5 and the four nearest texel
// centres. A tap beyond the face's edge (the outer half texel) reads the texel of the neighbouring face that its
// centre's direction falls on, so a read blends across a seam instead of clamping: seamless filtering, as OpenGL's
// TEXTURE_CUBE_MAP_SEAMLESS, Direct3D 10+, Vulkan, Metal and WebGL2 do it. Non-finite texels read as 0.
// Used by the preview (host/products/preview.h), cube_size: auto (host/stages/cube_size_by_content.h), levels: auto
// (host/stages/chain_tail_by_content.h) and envbake verify's check of a dropped level.
#pragma once
#include "core/conventions.h"
#include "core/cube_map.h"

namespace envbake {

struct Rgb3 {
  double r = 0, g = 0, b = 0;
};
inline Rgb3 operator+(Rgb3 a, Rgb3 b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
inline Rgb3 operator*(double s, Rgb3 c) { return {s * c.r, s * c.g, s * c.b}; }

// Texel (i, j) of `face`, non-finite channels read as 0.
Rgb3 cubeTexel(const CubeMap& c, int face, int i, int j);

// The seamless bilinear read of c in direction d (any length).
Rgb3 sampleCube(const CubeMap& c, Vec3 d);

// c as a GPU reads it at the texel centres of a face-size n cube: sampleCube in each centre's direction.
CubeMap readAtTexelCentres(const CubeMap& c, int n);

}  // namespace envbake
