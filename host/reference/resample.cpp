#include "reference/resample.h"

#include <algorithm>
#include <cmath>

#include "conventions.h"

namespace envbake::reference {

namespace {

struct Splitter {
  const EquirectImage& src;
  int n;
  int maxDepth;  // for the texel being split
  ReferenceCube& out;

  // Cube texel (face * n * n + j * n + i) seen in direction (phi, z) of the source, after the yaw.
  int texelAt(double phi, double z) const {
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3 d = rotateY({s * std::cos(phi), z, s * std::sin(phi)}, src.yaw_deg);
    const FaceCoord fc = directionToFace(d);
    const int i = std::clamp(int(std::floor((fc.a + 1.0) * 0.5 * n)), 0, n - 1);
    const int j = std::clamp(int(std::floor((fc.b + 1.0) * 0.5 * n)), 0, n - 1);
    return (fc.face * n + j) * n + i;
  }

  void credit(int texel, const float* L, double area) {
    for (int ch = 0; ch < 3; ++ch) out.rgb[size_t(texel) * 3 + ch] += L[ch] * area;
    out.area[size_t(texel)] += area;
  }

  // Piece [phi0, phi1] x [z1, z0] (z0 > z1) of a source texel with radiance L.
  void split(double phi0, double phi1, double z0, double z1, const float* L, int depth) {
    const double area = (phi1 - phi0) * (z0 - z1);
    const int c = texelAt(phi0, z0);
    if (c == texelAt(phi1, z0) && c == texelAt(phi0, z1) && c == texelAt(phi1, z1)) return credit(c, L, area);
    if (depth == maxDepth) return credit(texelAt(0.5 * (phi0 + phi1), 0.5 * (z0 + z1)), L, area);
    const double pm = 0.5 * (phi0 + phi1), zm = 0.5 * (z0 + z1);
    split(phi0, pm, z0, zm, L, depth + 1);
    split(pm, phi1, z0, zm, L, depth + 1);
    split(phi0, pm, zm, z1, L, depth + 1);
    split(pm, phi1, zm, z1, L, depth + 1);
  }
};

}  // namespace

ReferenceCube resampleEquirectToCube(const EquirectImage& src, int n, int baseDepth, int extraDepth) {
  ReferenceCube out;
  out.size = n;
  out.rgb.assign(size_t(6) * n * n * 3, 0.0);
  out.area.assign(size_t(6) * n * n, 0.0);
  Splitter sp{src, n, baseDepth, out};
  const int w = src.width, h = src.height;
  double energy = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float* L = src.at(i, j);
      energy += luminance(L[0], L[1], L[2]) * equirectRowSolidAngle(j, w, h);
    }
  const double meanY = energy / (4.0 * kPi);
  // Start from pieces well below the smallest cube texel (a third of 2/n across, at the face corners), so that
  // the corner test never sees a piece that spans a whole cube texel.
  const double smallestCubeTexel = (2.0 / n) / 3.0;
  const int gridPhi = std::max(1, int(std::ceil(2.0 * (2.0 * kPi / w) / smallestCubeTexel)));
  const int gridTheta = std::max(1, int(std::ceil(2.0 * (kPi / h) / smallestCubeTexel)));
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const float* L = src.at(i, j);
      const double y = luminance(L[0], L[1], L[2]);
      const int extra = (meanY > 0 && y > meanY) ? int(std::ceil(std::log2(y / meanY))) : 0;
      sp.maxDepth = baseDepth + std::min(extra, extraDepth);
      for (int gj = 0; gj < gridTheta; ++gj) {
        // Split the row evenly in theta (pieces of similar shape), integrate exactly in z = cos theta.
        const double t0 = kPi * (j + double(gj) / gridTheta) / h, t1 = kPi * (j + double(gj + 1) / gridTheta) / h;
        const double z0 = std::cos(t0), z1 = std::cos(t1);
        for (int gi = 0; gi < gridPhi; ++gi) {
          const double p0 = 2.0 * kPi * (i + double(gi) / gridPhi) / w - kPi;
          const double p1 = 2.0 * kPi * (i + double(gi + 1) / gridPhi) / w - kPi;
          sp.split(p0, p1, z0, z1, L, 0);
        }
      }
    }
  }
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const size_t t = (size_t(f) * n + j) * n + i;
        const double omega = cubeTexelSolidAngle(i, j, n);
        for (int ch = 0; ch < 3; ++ch) out.rgb[t * 3 + ch] /= omega;
      }
  return out;
}

}  // namespace envbake::reference
