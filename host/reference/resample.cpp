#include "reference/resample.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <unordered_map>

#include "conventions.h"

namespace envbake::reference {

namespace {

// Solid-angle weighted mean luminance: the integral of Y over the sphere / 4 pi.
double meanLuminance(const EquirectImage& src) {
  double energy = 0;
  for (int j = 0; j < src.height; ++j)
    for (int i = 0; i < src.width; ++i) {
      const float* L = src.at(i, j);
      energy += luminance(L[0], L[1], L[2]) * equirectRowSolidAngle(j, src.width, src.height);
    }
  return energy / (4.0 * kPi);
}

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
  const double meanY = meanLuminance(src);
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

std::vector<std::array<double, 3>> boxFilteredTexels(const EquirectImage& img, int n, int s,
                                                     const std::vector<TexelId>& texels) {
  const int w = img.width, h = img.height;
  const double threshold = 16.0 * meanLuminance(img);
  // The capped part of texel (i, j) is scale(i, j) * L.
  auto scale = [&](const float* L) {
    const double y = luminance(L[0], L[1], L[2]);
    return y > threshold && threshold > 0 ? threshold / y : 1.0;
  };

  // The excess, split exactly, into the cube texels that are asked for.
  std::unordered_map<size_t, size_t> wanted;  // cube texel index -> position in texels
  for (size_t k = 0; k < texels.size(); ++k)
    wanted[(size_t(texels[k].face) * n + texels[k].j) * n + texels[k].i] = k;
  std::vector<std::array<double, 3>> excess(texels.size(), {0, 0, 0});
  constexpr int kPieces = 64;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float* L = img.at(i, j);
      const double keep = scale(L);
      if (keep >= 1.0) continue;
      const double z0 = std::cos(kPi * j / h), z1 = std::cos(kPi * (j + 1) / h);
      const double area = (2.0 * kPi / w) * (z0 - z1) / (kPieces * kPieces);
      for (int q = 0; q < kPieces; ++q) {
        const double z = z0 + (z1 - z0) * (q + 0.5) / kPieces, r = std::sqrt(std::max(0.0, 1.0 - z * z));
        for (int p = 0; p < kPieces; ++p) {
          const double phi = 2.0 * kPi * (i + (p + 0.5) / kPieces) / w - kPi;
          const FaceCoord fc = directionToFace(rotateY({r * std::cos(phi), z, r * std::sin(phi)}, img.yaw_deg));
          const int ci = std::clamp(int(std::floor((fc.a + 1.0) * 0.5 * n)), 0, n - 1);
          const int cj = std::clamp(int(std::floor((fc.b + 1.0) * 0.5 * n)), 0, n - 1);
          const auto it = wanted.find((size_t(fc.face) * n + cj) * n + ci);
          if (it == wanted.end()) continue;
          for (int c = 0; c < 3; ++c) excess[it->second][c] += (1.0 - keep) * L[c] * area;
        }
      }
    }

  std::vector<std::array<double, 3>> out(texels.size());
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned th = 0; th < threads; ++th)
    pool.emplace_back([&, th] {
      for (size_t k = th; k < texels.size(); k += threads) {
        const TexelId& x = texels[k];
        double acc[3] = {0, 0, 0}, wsum = 0;
        for (int q = 0; q < s; ++q)
          for (int p = 0; p < s; ++p) {
            const double a = 2.0 * (x.i + (p + 0.5) / s) / n - 1.0, b = 2.0 * (x.j + (q + 0.5) / s) / n - 1.0;
            const double wt = std::pow(1.0 + a * a + b * b, -1.5);
            const UV uv = directionToEquirect(rotateY(normalize(cubeDirection(x.face, a, b)), -img.yaw_deg));
            const int i = std::min(int(uv.u * w), w - 1);
            const int j = std::min(int(uv.v * h), h - 1);
            const float* px = img.at(i, j);
            const double keep = scale(px);
            for (int c = 0; c < 3; ++c) acc[c] += wt * keep * px[c];
            wsum += wt;
          }
        const double omega = cubeTexelSolidAngle(x.i, x.j, n);
        for (int c = 0; c < 3; ++c) out[k][c] = acc[c] / wsum + excess[k][c] / omega;
      }
    });
  for (auto& t : pool) t.join();
  return out;
}

}  // namespace envbake::reference
