// A cube mip pyramid with one-texel borders, the source that kernels/specular.cl filters.
//
// Level p has face size max(N0 >> p, 1) and is the exact box filter of level p - 1: each texel is the
// solid-angle-weighted mean of its four children (a coarse texel is exactly the union of its children), so
// every level keeps the energy of the base. Each face is stored (np + 2)^2 with a border ring holding the
// texel of the neighbouring face that the border texel's direction falls into, so a bilinear read near an edge
// blends across it instead of clamping: no seam.
#pragma once
#include <cstddef>
#include <vector>

#include "core/cube_map.h"

namespace envbake {

struct CubePyramid {
  std::vector<int> sizes;        // face size of each level, N0 down to 1
  std::vector<size_t> offsets;   // first texel of each level in rgba
  std::vector<float> rgba;       // all levels, bordered faces, 4 floats per texel (w unused)

  int levels() const { return int(sizes.size()); }
  // Interior texel (i, j) of a face of level p.
  const float* at(int p, int face, int i, int j) const {
    const int s = sizes[p] + 2;
    return &rgba[(offsets[p] + (size_t(face) * s + j + 1) * s + i + 1) * 4];
  }
};

CubePyramid buildCubePyramid(const CubeMap& base);

// The exact box filter of a cube to face size n (base.size / n a power of two): each texel the solid-angle-weighted
// mean of the texels it is made of, so energy is kept.
CubeMap downsampleCube(const CubeMap& base, int n);

}  // namespace envbake
