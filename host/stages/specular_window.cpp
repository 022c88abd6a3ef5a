#include "stages/specular_window.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/conventions.h"
#include "core/parallel_for.h"

namespace envbake {

std::vector<WindowRing> windowRings(int np, double alpha) {
  std::vector<WindowRing> rings;
  const double inf = std::numeric_limits<double>::infinity();
  double inner = 0;
  for (int face = np, i = 1;; face /= 2, ++i) {
    // where the next, coarser ring starts
    const double next = std::max(kWindowTexels * 2.0 / (face / 2), kWindowLobes * alpha * std::ldexp(1.0, i - 1));
    const bool last = face / 2 < kWindowCoarsest || next >= kPi;
    WindowRing r{face, inner, last ? inf : kWindowBand * next, 2, 3, -3, -2};
    if (inner > 0) r.band_lo_in = std::cos(std::min(kWindowBand * inner, kPi)), r.band_hi_in = std::cos(inner);
    if (!last) r.band_lo_out = std::cos(std::min(kWindowBand * next, kPi)), r.band_hi_out = std::cos(next);
    rings.push_back(r);
    if (last) return rings;
    inner = next;
  }
}

double windowTerms(int np, int n, double alpha) {
  const double reach = std::atan(3.5 * std::sqrt(2.0) * 2.0 / n);
  double terms = 0;
  for (const WindowRing& r : windowRings(np, alpha)) {
    const double lo = std::max(0.0, r.inner - reach), hi = std::min({r.outer + reach, 0.5 * kPi + reach, kPi});
    terms += 2 * kPi * (std::cos(lo) - std::cos(hi)) / (4 * kPi / (6.0 * r.face_size * r.face_size));
  }
  return terms;
}

namespace {

Vec3 texelCentre(int face, int i, int j, int n) {
  return glm::normalize(cubeDirection(face, texelCoord(i, n), texelCoord(j, n)));
}

// The largest angle from the centre of the face rectangle [i0, i1) x [j0, j1] (texel units of an n face) to its corners:
// the cap around the centre holds the whole rectangle (its gnomonic image is convex).
double rectRadius(int face, double i0, double j0, double i1, double j1, int n, Vec3 centre) {
  double c = 1;
  for (double i : {i0, i1})
    for (double j : {j0, j1})
      c = std::min(c, glm::dot(centre, glm::normalize(cubeDirection(face, 2 * i / n - 1, 2 * j / n - 1))));
  return std::acos(std::clamp(c, -1.0, 1.0));
}

// Texels whose centre lies at an angle A from the tile's centre with A - reach < outer, A + reach > inner, and
// A - reach < pi / 2 (the lobe is 0 beyond the horizon), as cosine bounds: dot > lo and dot < hi.
struct CosRange {
  double lo, hi;
};
CosRange cosRange(const WindowRing& r, double reach) {
  const double margin = 1e-4;  // float rounding of the kernel's cosines: a wider list only costs terms
  const double far = std::min({r.outer + reach, 0.5 * kPi + reach, kPi}) + margin, near = r.inner - reach - margin;
  return {far >= kPi ? -2.0 : std::cos(far), near <= 0 ? 2.0 : std::cos(near)};
}

// The blocks of kWindowCoarsest-level texels that candidate texels are searched in, with their caps.
struct Block {
  int face, i, j;
  Vec3 centre;
  double radius;
};
std::vector<Block> blocks(int size) {
  std::vector<Block> out;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        const Vec3 c = texelCentre(f, i, j, size);
        out.push_back({f, i, j, c, rectRadius(f, i, j, i + 1, j + 1, size, c)});
      }
  return out;
}


// The rotation that takes face 0's grid onto face f's: M cube_direction(0, a, b) = cube_direction(f, a, b). Every face
// has the same handedness (u x v = -o), so M is a rotation of the cube, and a list made for a tile of face 0 is, texel
// for texel through M, the list of the same tile of face f.
std::array<Vec3, 3> faceRotation(int f) {
  const Vec3 o0 = cubeDirection(0, 0, 0), u0 = cubeDirection(0, 1, 0) - o0, v0 = cubeDirection(0, 0, 1) - o0;
  const Vec3 o = cubeDirection(f, 0, 0), u = cubeDirection(f, 1, 0) - o, v = cubeDirection(f, 0, 1) - o;
  // M = [o u v] [o0 u0 v0]^T, as its three rows.
  std::array<Vec3, 3> m;
  for (int r = 0; r < 3; ++r) m[r] = o[r] * o0 + u[r] * u0 + v[r] * v0;
  return m;
}

// The texel of an np level that the rotation m takes texel k (face-major, row-major) to.
int rotatedTexel(const std::array<Vec3, 3>& m, int k, int np) {
  const int g = k / (np * np), j = k / np % np, i = k % np;
  const Vec3 d = cubeDirection(g, texelCoord(i, np), texelCoord(j, np));
  const FaceCoord fc = directionToFace(Vec3(glm::dot(m[0], d), glm::dot(m[1], d), glm::dot(m[2], d)));
  const int i2 = int(std::floor((fc.a + 1) * np / 2)), j2 = int(std::floor((fc.b + 1) * np / 2));
  return (fc.face * np + std::clamp(j2, 0, np - 1)) * np + std::clamp(i2, 0, np - 1);
}

// One ring's texels for a tile of face 0 with this centre and reach, as indices within the level.
void ringTexels(const WindowRing& ring, const WindowLevel& l, const std::vector<Block>& blk, double blockRadius,
                int blockSize, Vec3 centre, double reach, std::vector<cl_int>& out) {
  const int sub = l.face_size / blockSize;
  const CosRange texel = cosRange(ring, reach), block = cosRange(ring, reach + blockRadius);
  const float* px = l.planes.data();
  const float* py = px + l.count;
  const float* pz = py + l.count;
  for (const Block& b : blk) {
    const double bd = glm::dot(centre, b.centre);
    if (bd <= block.lo || bd >= block.hi) continue;
    for (int j = b.j * sub; j < (b.j + 1) * sub; ++j)
      for (int i = b.i * sub; i < (b.i + 1) * sub; ++i) {
        const int k = (b.face * l.face_size + j) * l.face_size + i;
        const double d = px[k] * centre.x + py[k] * centre.y + pz[k] * centre.z;
        if (d > texel.lo && d < texel.hi) out.push_back(k);
      }
  }
}

// Face f's copy of every level's table, one level after another (at base[r]): its entry k is the texel that face f's
// rotation takes texel k to. The padding keeps solid angle 0.
void faceTables(const std::vector<WindowLevel>& levels, const std::vector<int>& base, WindowLists& out) {
  out.texels.assign(size_t(6) * 7 * out.stride, 0.0f);
  parallelFor(6, [&](size_t f) {
    const std::array<Vec3, 3> m = faceRotation(int(f));
    for (size_t r = 0; r < levels.size(); ++r) {
      const WindowLevel& l = levels[r];
      const int np = l.face_size;
      float* table = out.texels.data() + f * 7 * out.stride + base[r];
      for (int g = 0; g < 6; ++g) {
        // The rotation takes face g's grid onto one face's grid: an affine map of (i, j), found from three texels.
        const int k00 = rotatedTexel(m, g * np * np, np);
        const int k10 = np > 1 ? rotatedTexel(m, g * np * np + 1, np) : k00;
        const int k01 = np > 1 ? rotatedTexel(m, g * np * np + np, np) : k00;
        const int di = k10 - k00, dj = k01 - k00;
        for (int j = 0; j < np; ++j)
          for (int i = 0; i < np; ++i) {
            const int k = (g * np + j) * np + i, src = k00 + i * di + j * dj;
            for (int c = 0; c < 7; ++c) table[size_t(c) * out.stride + k] = l.planes[size_t(c) * l.count + src];
          }
      }
    }
  });
}

// Each ring's s_i and s_{i+1}, s(c) = clamp((c - lo) / (hi - lo), 0, 1), as slope and offset: clamp(c slope + offset, 0, 1).
std::vector<cl_float4> rampBands(const std::vector<WindowRing>& rings) {
  auto ramp = [](double lo, double hi, float* out) {
    out[0] = float(1 / (hi - lo));
    out[1] = float(-lo / (hi - lo));
  };
  std::vector<cl_float4> bands;
  for (const WindowRing& r : rings) {
    cl_float4 b;
    ramp(r.band_lo_in, r.band_hi_in, &b.s[0]);
    ramp(r.band_lo_out, r.band_hi_out, &b.s[2]);
    bands.push_back(b);
  }
  return bands;
}

// Face 0's tiles' lists (per tile, per ring, indices within the ring's level) and each tile's reach: the angle from its
// centre to its farthest texel centre.
void faceZeroLists(const std::vector<WindowRing>& rings, const std::vector<WindowLevel>& levels, int n,
                   std::vector<std::vector<std::vector<cl_int>>>& lists, std::vector<double>& reach) {
  const int tiles = n / 8, blockSize = std::min(kWindowCoarsest, levels.back().face_size);
  const std::vector<Block> blk = blocks(blockSize);
  double blockRadius = 0;
  for (const Block& b : blk) blockRadius = std::max(blockRadius, b.radius);
  lists.assign(size_t(tiles) * tiles, std::vector<std::vector<cl_int>>(rings.size()));
  reach.assign(size_t(tiles) * tiles, 0.0);
  parallelFor(lists.size(), [&](size_t t) {
    const int tj = int(t) / tiles, ti = int(t) % tiles;
    const Vec3 centre = glm::normalize(cubeDirection(0, 2.0 * (8 * ti + 4) / n - 1, 2.0 * (8 * tj + 4) / n - 1));
    reach[t] = rectRadius(0, 8 * ti + 0.5, 8 * tj + 0.5, 8 * ti + 7.5, 8 * tj + 7.5, n, centre);  // corner texels
    for (size_t r = 0; r < rings.size(); ++r)
      ringTexels(rings[r], levels[r], blk, blockRadius, blockSize, centre, reach[t], lists[t][r]);
  });
}

}  // namespace

WindowLists windowLists(const std::vector<WindowRing>& rings, const std::vector<WindowLevel>& levels, int n) {
  if (n % 8 != 0 || levels.size() != rings.size()) throw std::logic_error("windowLists: bad arguments (internal error)");
  WindowLists out;
  std::vector<int> base;
  for (const WindowLevel& l : levels) base.push_back(std::exchange(out.stride, out.stride + l.count));
  faceTables(levels, base, out);
  out.bands = rampBands(rings);
  std::vector<std::vector<std::vector<cl_int>>> face0;
  std::vector<double> reach;
  faceZeroLists(rings, levels, n, face0, reach);
  out.first.push_back(0);
  for (const auto& tile : face0)
    for (size_t r = 0; r < rings.size(); ++r) {
      for (cl_int k : tile[r]) out.entries.push_back(base[r] + k);
      out.first.push_back(cl_int(out.entries.size()));
    }
  for (double r : reach) out.horizon.push_back(cl_float(-std::sin(std::min(r + 1e-3, 0.5 * kPi))));
  out.mean_terms = double(out.entries.size()) / double(face0.size());
  return out;
}

}  // namespace envbake
