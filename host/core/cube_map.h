// A cube map in memory: six N x N faces of linear RGB floats in the order +X, -X, +Y, -Y, +Z, -Z, row 0 at the top.
#pragma once
#include <cstddef>
#include <vector>

namespace envbake {

struct CubeMap {
  int size = 0;
  std::vector<float> rgb;  // 6 * size * size * 3

  CubeMap() = default;
  explicit CubeMap(int n) : size(n), rgb(size_t(6) * n * n * 3, 0.0f) {}
  size_t texelIndex(int face, int i, int j) const { return (size_t(face) * size + j) * size + i; }
  float* at(int face, int i, int j) { return &rgb[texelIndex(face, i, j) * 3]; }
  const float* at(int face, int i, int j) const { return &rgb[texelIndex(face, i, j) * 3]; }
};

// Integral of luminance over the sphere: sum of Y * exact texel solid angle.
double cubeEnergy(const CubeMap& cube);

}  // namespace envbake
