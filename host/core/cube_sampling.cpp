#include "core/cube_sampling.h"

#include <algorithm>
#include <cmath>

namespace envbake {

namespace {

double finiteOrZero(float v) { return std::isfinite(v) ? double(v) : 0.0; }

int texelIndexOf(double a, int n) { return std::clamp(int(std::floor((a + 1.0) * 0.5 * n)), 0, n - 1); }

// Texel (i, j) of `face` where i or j lies one step beyond the face: the texel of the neighbouring face that the
// direction of its centre falls on.
Rgb3 texelAcrossEdge(const CubeMap& c, int face, int i, int j) {
  const int n = c.size;
  const FaceCoord f = directionToFace(cubeDirection(face, texelCoord(i, n), texelCoord(j, n)));
  return cubeTexel(c, f.face, texelIndexOf(f.a, n), texelIndexOf(f.b, n));
}

Rgb3 tap(const CubeMap& c, int face, int i, int j) {
  const int n = c.size;
  if (i >= 0 && i < n && j >= 0 && j < n) return cubeTexel(c, face, i, j);
  return texelAcrossEdge(c, face, i, j);
}

}  // namespace

Rgb3 cubeTexel(const CubeMap& c, int face, int i, int j) {
  const float* t = c.at(face, i, j);
  return {finiteOrZero(t[0]), finiteOrZero(t[1]), finiteOrZero(t[2])};
}

Rgb3 sampleCube(const CubeMap& c, Vec3 d) {
  const FaceCoord f = directionToFace(d);
  const int n = c.size;
  const double s = (f.a + 1.0) * 0.5 * n - 0.5, t = (f.b + 1.0) * 0.5 * n - 0.5;
  const int i0 = int(std::floor(s)), j0 = int(std::floor(t));
  const double fs = s - i0, ft = t - j0;
  const bool inside = i0 >= 0 && j0 >= 0 && i0 + 1 < n && j0 + 1 < n;  // all four taps on this face
  const Rgb3 t00 = inside ? cubeTexel(c, f.face, i0, j0) : tap(c, f.face, i0, j0);
  const Rgb3 t10 = inside ? cubeTexel(c, f.face, i0 + 1, j0) : tap(c, f.face, i0 + 1, j0);
  const Rgb3 t01 = inside ? cubeTexel(c, f.face, i0, j0 + 1) : tap(c, f.face, i0, j0 + 1);
  const Rgb3 t11 = inside ? cubeTexel(c, f.face, i0 + 1, j0 + 1) : tap(c, f.face, i0 + 1, j0 + 1);
  return (1 - ft) * ((1 - fs) * t00 + fs * t10) + ft * ((1 - fs) * t01 + fs * t11);
}

CubeMap readAtTexelCentres(const CubeMap& c, int n) {
  CubeMap read(n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Rgb3 v = sampleCube(c, cubeDirection(f, texelCoord(i, n), texelCoord(j, n)));
        float* t = read.at(f, i, j);
        t[0] = float(v.r), t[1] = float(v.g), t[2] = float(v.b);
      }
  return read;
}

}  // namespace envbake
