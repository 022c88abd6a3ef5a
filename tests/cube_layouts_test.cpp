// host/io/cube_layouts.cpp: round trips, orientation proofs that do not use the implementation's tables (OpenEXR's
// ImfEnvmap.cpp formulas re-derived here, cross continuity, a real OpenEXR cube's seams) and cube -> equirect.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "core/conventions.h"
#include "io/cube_layouts.h"
#include "test_support.h"

using namespace envbake;

namespace {

const CubeLayout kAllLayouts[] = {CubeLayout::HorizontalCross, CubeLayout::VerticalCross, CubeLayout::ExrCubeStrip,
                                  CubeLayout::VerticalStrip, CubeLayout::HorizontalStrip};

Vec3 texelDir(int face, int i, int j, int n) {
  return glm::normalize(cubeDirection(face, texelCoord(i, n), texelCoord(j, n)));
}

// A cube whose texels hold their own (unit) direction as rgb.
CubeMap directionCube(int n) {
  CubeMap c(n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 d = texelDir(f, i, j, n);
        float* p = c.at(f, i, j);
        p[0] = float(d.x), p[1] = float(d.y), p[2] = float(d.z);
      }
  return c;
}

// ---- OpenEXR ImfEnvmap.cpp, namespace CubeMap, re-derived (float arithmetic replaced by double) ----
// Faces CUBEFACE_POS_X .. CUBEFACE_NEG_Z = 0 .. 5; the data window of an N x 6N image is (0, 0) - (N-1, 6N-1).
struct ExrV2 {
  double x, y;
};
// dataWindowForFace: min = (0, face * sof), max = min + sof - 1.
// pixelPosition(face, dataWindow, positionInFace).
ExrV2 exrPixelPosition(int face, int sof, ExrV2 pif) {
  const double minx = 0, miny = double(face) * sof, maxx = minx + sof - 1, maxy = miny + sof - 1;
  switch (face) {
    case 0: return {minx + pif.y, maxy - pif.x};  // CUBEFACE_POS_X
    case 1: return {maxx - pif.y, maxy - pif.x};  // CUBEFACE_NEG_X
    case 2: return {minx + pif.x, maxy - pif.y};  // CUBEFACE_POS_Y
    case 3: return {minx + pif.x, miny + pif.y};  // CUBEFACE_NEG_Y
    case 4: return {maxx - pif.x, maxy - pif.y};  // CUBEFACE_POS_Z
    default: return {minx + pif.x, maxy - pif.y};  // CUBEFACE_NEG_Z
  }
}
// direction(face, dataWindow, positionInFace).
Vec3 exrDirection(int face, int sof, ExrV2 pif) {
  ExrV2 pos{0, 0};
  if (sof > 1) pos = {pif.x / (sof - 1) * 2 - 1, pif.y / (sof - 1) * 2 - 1};
  switch (face) {
    case 0: return {1, pos.x, pos.y};
    case 1: return {-1, pos.x, pos.y};
    case 2: return {pos.x, 1, pos.y};
    case 3: return {pos.x, -1, pos.y};
    case 4: return {pos.x, pos.y, 1};
    default: return {pos.x, pos.y, -1};
  }
}
// faceAndPixelPosition(direction, dataWindow, face, pif).
void exrFaceAndPixelPosition(Vec3 d, int sof, int* face, ExrV2* pif) {
  const double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  if (ax >= ay && ax >= az) {
    *pif = {(d.y / ax + 1) / 2 * (sof - 1), (d.z / ax + 1) / 2 * (sof - 1)};
    *face = d.x > 0 ? 0 : 1;
  } else if (ay >= az) {
    *pif = {(d.x / ay + 1) / 2 * (sof - 1), (d.z / ay + 1) / 2 * (sof - 1)};
    *face = d.y > 0 ? 2 : 3;
  } else {
    *pif = {(d.x / az + 1) / 2 * (sof - 1), (d.y / az + 1) / 2 * (sof - 1)};
    *face = d.z > 0 ? 4 : 5;
  }
}
// LatLongMap::latLong(dataWindow, pixelPosition) + direction, written for u = (x - min.x) / (max.x - min.x) and
// v likewise in [0, 1].
Vec3 exrLatLongDirection(double u, double v) {
  const double lat = -kPi * (v - 0.5), lon = -2 * kPi * (u - 0.5);
  return {std::sin(lon) * std::cos(lat), std::sin(lat), std::cos(lon) * std::cos(lat)};
}

// An N x 6N OpenEXR cube image whose pixel at exrPixelPosition(face, pif) holds (face, pif.x, pif.y).
std::vector<float> exrLabelImage(int n) {
  std::vector<float> img(size_t(n) * 6 * n * 3, -1.0f);
  for (int face = 0; face < 6; ++face)
    for (int py = 0; py < n; ++py)
      for (int px = 0; px < n; ++px) {
        const ExrV2 pos = exrPixelPosition(face, n, {double(px), double(py)});
        const int x = int(pos.x), y = int(pos.y);
        EXPECT_TRUE(x >= 0 && x < n && y >= face * n && y < (face + 1) * n);
        float* p = &img[(size_t(y) * n + x) * 3];
        EXPECT_EQ(p[0], -1.0f) << "pixelPosition is not one to one";
        p[0] = float(face), p[1] = float(px), p[2] = float(py);
      }
  return img;
}

// The texel of our cube one step (di, dj) from (i, j) of face f, across an edge if need be.
void stepTexel(int n, int f, int i, int j, int di, int dj, int* f2, int* i2, int* j2) {
  const double a = 2.0 * (i + di + 0.5) / n - 1.0, b = 2.0 * (j + dj + 0.5) / n - 1.0;
  const FaceCoord fc = directionToFace(cubeDirection(f, a, b));
  *f2 = fc.face;
  *i2 = std::clamp(int(std::floor((fc.a + 1) * 0.5 * n)), 0, n - 1);
  *j2 = std::clamp(int(std::floor((fc.b + 1) * 0.5 * n)), 0, n - 1);
}

}  // namespace

TEST(CubeLayouts, RoundTripIsTheIdentityForEveryLayout) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.01f, 100.0f);
  for (int n : {1, 4, 5}) {
    CubeMap cube(n);
    for (float& v : cube.rgb) v = u(rng);
    for (CubeLayout l : kAllLayouts) {
      int w = 0, h = 0;
      const std::vector<float> img = layoutFromCube(cube, l, &w, &h);
      ASSERT_EQ(img.size(), size_t(w) * h * 3);
      CubeLayout detected;
      ASSERT_TRUE(cubeLayoutFromAspect(w, h, &detected)) << cubeLayoutName(l);
      if (l != CubeLayout::ExrCubeStrip) {
        EXPECT_EQ(detected, l);
      }
      // Every texel lands on its own pixel; the rest of the image (unused cells) is black.
      size_t nonzero = 0;
      for (size_t k = 0; k < img.size() / 3; ++k) nonzero += (img[3 * k] != 0.0f);
      EXPECT_EQ(nonzero, size_t(6) * n * n) << cubeLayoutName(l);
      const CubeMap back = cubeFromLayout(img, w, h, l);
      EXPECT_EQ(back.size, n);
      EXPECT_EQ(back.rgb, cube.rgb) << cubeLayoutName(l) << " n=" << n;
    }
  }
}

TEST(CubeLayouts, SizesAndNames) {
  const CubeMap cube(8);
  int w, h;
  layoutFromCube(cube, CubeLayout::HorizontalCross, &w, &h);
  EXPECT_EQ(w, 32); EXPECT_EQ(h, 24);
  layoutFromCube(cube, CubeLayout::VerticalCross, &w, &h);
  EXPECT_EQ(w, 24); EXPECT_EQ(h, 32);
  layoutFromCube(cube, CubeLayout::ExrCubeStrip, &w, &h);
  EXPECT_EQ(w, 8); EXPECT_EQ(h, 48);
  layoutFromCube(cube, CubeLayout::VerticalStrip, &w, &h);
  EXPECT_EQ(w, 8); EXPECT_EQ(h, 48);
  layoutFromCube(cube, CubeLayout::HorizontalStrip, &w, &h);
  EXPECT_EQ(w, 48); EXPECT_EQ(h, 8);

  CubeLayout l;
  EXPECT_TRUE(cubeLayoutFromAspect(1024, 768, &l)); EXPECT_EQ(l, CubeLayout::HorizontalCross);
  EXPECT_TRUE(cubeLayoutFromAspect(768, 1024, &l)); EXPECT_EQ(l, CubeLayout::VerticalCross);
  EXPECT_TRUE(cubeLayoutFromAspect(256, 1536, &l)); EXPECT_EQ(l, CubeLayout::VerticalStrip);
  EXPECT_TRUE(cubeLayoutFromAspect(1536, 256, &l)); EXPECT_EQ(l, CubeLayout::HorizontalStrip);
  EXPECT_FALSE(cubeLayoutFromAspect(1024, 512, &l));  // equirect: not here
  EXPECT_FALSE(cubeLayoutFromAspect(1000, 1000, &l));
  EXPECT_FALSE(cubeLayoutFromAspect(1026, 769, &l));  // 4:3-ish but not whole faces
  EXPECT_FALSE(cubeLayoutFromAspect(0, 0, &l));

  EXPECT_EQ(cubeLayoutName(CubeLayout::HorizontalCross), "horizontal-cross");
  EXPECT_EQ(cubeLayoutName(CubeLayout::VerticalCross), "vertical-cross");
  EXPECT_EQ(cubeLayoutName(CubeLayout::ExrCubeStrip), "exr-cube");
  EXPECT_EQ(cubeLayoutName(CubeLayout::VerticalStrip), "vertical-strip");
  EXPECT_EQ(cubeLayoutName(CubeLayout::HorizontalStrip), "horizontal-strip");
}

TEST(CubeLayouts, RejectsSizesThatDoNotFitAndSaysWhatItExpects) {
  const std::vector<float> img(size_t(100) * 60 * 3, 1.0f);
  try {
    cubeFromLayout(img, 100, 60, CubeLayout::HorizontalCross);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("100 x 60"), std::string::npos) << msg;
    EXPECT_NE(msg.find("100 x 75"), std::string::npos) << msg;
  }
  EXPECT_THROW(cubeFromLayout(img, 100, 60, CubeLayout::VerticalCross), std::runtime_error);
  EXPECT_THROW(cubeFromLayout(img, 100, 60, CubeLayout::ExrCubeStrip), std::runtime_error);
  EXPECT_THROW(cubeFromLayout(img, 100, 60, CubeLayout::HorizontalStrip), std::runtime_error);
  // The right shape but the wrong number of floats.
  EXPECT_THROW(cubeFromLayout(img, 10, 60, CubeLayout::VerticalStrip), std::runtime_error);
  EXPECT_THROW(cubeToEquirect(CubeMap(4), 33), std::runtime_error);
}

// OpenEXR's latlong and ours share the world frame (u_ours = u_exr + 0.25): the cube comparisons below can compare
// OpenEXR's cube directions with ours as they are.
TEST(CubeLayouts, OpenExrWorldFrameIsOurs) {
  for (double u : {0.0, 0.1, 0.25, 0.5, 0.6, 0.75, 0.9})
    for (double v : {0.05, 0.3, 0.5, 0.8}) {
      const Vec3 e = exrLatLongDirection(u, v);
      const Vec3 o = equirectDirection(std::fmod(u + 0.25, 1.0), v);
      EXPECT_NEAR(glm::dot(e, o), 1.0, 1e-12) << u << " " << v;
    }
  // +Y at the top, +Z at the centre column, +X a quarter width in from the left.
  EXPECT_NEAR(exrLatLongDirection(0.5, 0.0).y, 1.0, 1e-12);
  EXPECT_NEAR(exrLatLongDirection(0.5, 0.5).z, 1.0, 1e-12);
  EXPECT_NEAR(exrLatLongDirection(0.25, 0.5).x, 1.0, 1e-12);
}

// Every pixel of an OpenEXR cube strip, with the direction ImfEnvmap.cpp gives it, lands in the texel of ours that
// looks the same way.
TEST(CubeLayouts, ExrCubeStripMatchesImfEnvmapPixelByPixel) {
  for (int n : {7, 8, 64}) {
    const std::vector<float> img = exrLabelImage(n);
    for (CubeLayout layout : {CubeLayout::ExrCubeStrip, CubeLayout::VerticalStrip}) {
      const CubeMap cube = cubeFromLayout(img, n, 6 * n, layout);
      double minDot = 2;
      int interiorChecked = 0;
      for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            const float* p = cube.at(f, i, j);
            const int exrFace = int(p[0]);
            const ExrV2 pif{p[1], p[2]};
            ASSERT_EQ(exrFace, f) << "texel (" << f << "," << i << "," << j << ") n=" << n;
            const Vec3 de = glm::normalize(exrDirection(exrFace, n, pif));
            minDot = std::min(minDot, glm::dot(de, texelDir(f, i, j, n)));
            // Away from the face's rim OpenEXR's direction lies strictly inside one of our texels: this one.
            if (pif.x > 0 && pif.x < n - 1 && pif.y > 0 && pif.y < n - 1) {
              const FaceCoord fc = directionToFace(de);
              EXPECT_EQ(fc.face, f);
              EXPECT_EQ(int(std::floor((fc.a + 1) * 0.5 * n)), i) << "n=" << n << " face " << f;
              EXPECT_EQ(int(std::floor((fc.b + 1) * 0.5 * n)), j) << "n=" << n << " face " << f;
              ++interiorChecked;
            }
            // Backwards: faceAndPixelPosition of our texel's centre, rounded, is the pixel this texel came from.
            int ef;
            ExrV2 epif;
            exrFaceAndPixelPosition(texelDir(f, i, j, n), n, &ef, &epif);
            EXPECT_EQ(ef, f);
            EXPECT_EQ(std::lround(epif.x), std::lround(pif.x));
            EXPECT_EQ(std::lround(epif.y), std::lround(pif.y));
          }
      EXPECT_EQ(interiorChecked, 6 * (n - 2) * (n - 2));
      // OpenEXR measures pixel centres edge to edge, we measure texel edges: the directions differ by up to
      // half a texel, and agree to dot > 0.9999 at n = 64.
      EXPECT_GT(minDot, n == 64 ? 0.9999 : 0.99) << "n=" << n;
    }
  }
}

TEST(CubeLayouts, ExrCubeStripSeveralPixelsByHand) {
  // Pixels of an N = 64 strip: (face, x, y inside the face's block). Their direction from ImfEnvmap.cpp (found by
  // inverting pixelPosition over the face) must be the direction of the texel cubeFromLayout puts them in.
  const int n = 64;
  const struct {
    int face, x, y;
  } pixels[] = {{0, 0, 0}, {0, 10, 50}, {1, 63, 5}, {2, 3, 60}, {3, 33, 1}, {4, 20, 40}, {5, 62, 31}, {5, 0, 63}};
  for (const auto& px : pixels) {
    std::vector<float> img(size_t(n) * 6 * n * 3, 0.0f);
    const int X = px.x, Y = px.face * n + px.y;
    img[(size_t(Y) * n + X) * 3] = 1.0f;
    // OpenEXR's position-in-face for that pixel.
    ExrV2 found{-1, -1};
    for (int py = 0; py < n; ++py)
      for (int pxx = 0; pxx < n; ++pxx) {
        const ExrV2 pos = exrPixelPosition(px.face, n, {double(pxx), double(py)});
        if (int(pos.x) == X && int(pos.y) == Y) found = {double(pxx), double(py)};
      }
    ASSERT_GE(found.x, 0);
    const Vec3 de = glm::normalize(exrDirection(px.face, n, found));
    const CubeMap cube = cubeFromLayout(img, n, 6 * n, CubeLayout::ExrCubeStrip);
    int hits = 0;
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          if (cube.at(f, i, j)[0] == 1.0f) {
            ++hits;
            EXPECT_GT(glm::dot(de, texelDir(f, i, j, n)), 0.9999)
                << "pixel face " << px.face << " (" << px.x << "," << px.y << ") -> texel " << f << " (" << i << ","
                << j << ")";
          }
    EXPECT_EQ(hits, 1);
  }
}

namespace {
// Checks a cross image of a direction cube: each cell's centre looks along its face's axis, and every pair of
// neighbouring pixels inside the cross (also across cell edges) holds neighbouring directions.
void checkCross(CubeLayout layout, int cols, int rows, const int cell[6][2], int n) {
  const CubeMap cube = directionCube(n);
  int w, h;
  const std::vector<float> img = layoutFromCube(cube, layout, &w, &h);
  ASSERT_EQ(w, cols * n);
  ASSERT_EQ(h, rows * n);
  auto dirAt = [&](int x, int y) {
    const float* p = &img[(size_t(y) * w + x) * 3];
    return Vec3(p[0], p[1], p[2]);
  };
  const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const Vec3 c = dirAt(cell[f][0] * n + n / 2, cell[f][1] * n + n / 2);  // n odd: the centre texel
    EXPECT_NEAR(glm::dot(c, axes[f]), 1.0, 1e-6) << cubeLayoutName(layout) << " face " << faceName(f);
  }
  auto inCross = [&](int x, int y) {
    const int cx = x / n, cy = y / n;
    for (int f = 0; f < 6; ++f)
      if (cell[f][0] == cx && cell[f][1] == cy) return true;
    return false;
  };
  // Neighbouring texels are at most ~2/n radians apart (face centre), anything across a wrong seam is far more.
  const double minDot = std::cos(2.5 / n);
  int seamPairs = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!inCross(x, y)) continue;
      for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        const int x2 = x + dx, y2 = y + dy;
        if (x2 >= w || y2 >= h || !inCross(x2, y2)) continue;
        const bool seam = (x2 / n != x / n) || (y2 / n != y / n);
        seamPairs += seam;
        EXPECT_GT(glm::dot(dirAt(x, y), dirAt(x2, y2)), minDot)
            << cubeLayoutName(layout) << " pixels (" << x << "," << y << ") (" << x2 << "," << y2 << ")"
            << (seam ? " across a cell edge" : "");
      }
    }
  EXPECT_EQ(seamPairs, 5 * n);  // five inner edges in either cross
}
}  // namespace

TEST(CubeLayouts, HorizontalCrossCentresAndSeams) {
  //        +Y
  //   -X   +Z   +X   -Z
  //        -Y
  const int cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  for (int n : {5, 9}) checkCross(CubeLayout::HorizontalCross, 4, 3, cell, n);

  // Spelled out: the texel just right of +Z's right edge is +X's left column, and they are neighbours; the
  // row wraps around: -Z's right edge meets -X's left edge.
  const int n = 9;
  const CubeMap cube = directionCube(n);
  int w, h;
  const std::vector<float> img = layoutFromCube(cube, CubeLayout::HorizontalCross, &w, &h);
  for (int k = 0; k < n; ++k) {
    const int y = n + k;
    const float* right = &img[(size_t(y) * w + 2 * n) * 3];
    const float* pzEdge = &img[(size_t(y) * w + 2 * n - 1) * 3];
    EXPECT_EQ(right[0], cube.at(PX, 0, k)[0]);
    EXPECT_EQ(pzEdge[0], cube.at(PZ, n - 1, k)[0]);
    EXPECT_GT(glm::dot(texelDir(PX, 0, k, n), texelDir(PZ, n - 1, k, n)), std::cos(2.5 / n));
    const Vec3 nzRight = texelDir(NZ, n - 1, k, n), nxLeft = texelDir(NX, 0, k, n);
    EXPECT_GT(glm::dot(nzRight, nxLeft), std::cos(2.5 / n));
    const float* a = &img[(size_t(y) * w + 4 * n - 1) * 3];
    const float* b = &img[(size_t(y) * w + 0) * 3];
    EXPECT_GT(a[0] * b[0] + a[1] * b[1] + a[2] * b[2], std::cos(2.5 / n));
  }
  // Up is up in the middle row, and +Y's bottom row meets +Z's top row.
  EXPECT_GT(img[(size_t(n) * w + n + n / 2) * 3 + 1], 0.5f);
  EXPECT_LT(img[(size_t(2 * n - 1) * w + n + n / 2) * 3 + 1], -0.5f);
}

TEST(CubeLayouts, VerticalCrossCentresAndSeams) {
  //        +Y
  //   -X   +Z   +X
  //        -Y
  //        -Z  (turned 180 degrees, so that its top edge meets -Y's bottom edge)
  const int cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {1, 3}};
  for (int n : {5, 9}) checkCross(CubeLayout::VerticalCross, 3, 4, cell, n);
  // The -Z cell's bottom row looks up (toward +Y, which it would meet if the column wrapped around), and its left
  // column leans to -X, like the -Y cell's above it.
  const int n = 9;
  int w, h;
  const std::vector<float> img = layoutFromCube(directionCube(n), CubeLayout::VerticalCross, &w, &h);
  EXPECT_GT(img[(size_t(4 * n - 1) * w + n + n / 2) * 3 + 1], 0.5f);
  EXPECT_LT(img[(size_t(3 * n + n / 2) * w + n) * 3 + 0], -0.5f);
  EXPECT_LT(img[(size_t(2 * n + n / 2) * w + n) * 3 + 0], -0.5f);
}

TEST(CubeLayouts, HorizontalStripIsOurFacesLeftToRight) {
  const int n = 5;
  const CubeMap cube = directionCube(n);
  int w, h;
  const std::vector<float> img = layoutFromCube(cube, CubeLayout::HorizontalStrip, &w, &h);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(img[(size_t(j) * w + f * n + i) * 3 + c], cube.at(f, i, j)[c]);
}

// Mean |log Y| steps at the rim of a cube read from an OpenEXR cube file: across each of the twelve edges (rim texel
// to its neighbour on the next face), one step inward, and the fraction of rim texels equal to their neighbour
// across the edge; read with our mapping and, for contrast, with the faces copied unflipped.
namespace {
struct EdgeSteps {
  double across = 0, inward = 0, equal = 0, naive_across = 0, naive_equal = 0;
};

EdgeSteps edgeStepsOfExrCube(const std::string& path) {
  EdgeSteps e;
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return e;
  const OIIO::ImageSpec spec = in->spec();
  const int w = spec.width, h = spec.height;
  EXPECT_EQ(h, 6 * w);
  std::vector<float> rgb(size_t(w) * h * 3);
  EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, rgb.data()));
  in->close();
  EXPECT_EQ(spec.get_string_attribute("textureformat"), "CubeFace Environment");

  const int n = w;
  auto logY = [](const float* p) { return std::log(std::max(1e-4, luminance(p[0], p[1], p[2]))); };
  auto steps = [&](const CubeMap& cube, double* across, double* inward, double* equalFraction) {
    double sa = 0, si = 0;
    int cnt = 0, equal = 0;
    for (int f = 0; f < 6; ++f)
      for (int k = 0; k < n; ++k) {
        const int rim[4][4] = {{0, k, -1, 0}, {n - 1, k, 1, 0}, {k, 0, 0, -1}, {k, n - 1, 0, 1}};
        for (const auto& r : rim) {
          int f2, i2, j2;
          stepTexel(n, f, r[0], r[1], r[2], r[3], &f2, &i2, &j2);
          EXPECT_NE(f2, f);
          const double y0 = logY(cube.at(f, r[0], r[1]));
          sa += std::fabs(y0 - logY(cube.at(f2, i2, j2)));
          equal += std::equal(cube.at(f, r[0], r[1]), cube.at(f, r[0], r[1]) + 3, cube.at(f2, i2, j2));
          si += std::fabs(y0 - logY(cube.at(f, r[0] - r[2], r[1] - r[3])));
          ++cnt;
        }
      }
    *across = sa / cnt;
    *inward = si / cnt;
    *equalFraction = double(equal) / cnt;
  };
  steps(cubeFromLayout(rgb, w, h, CubeLayout::ExrCubeStrip), &e.across, &e.inward, &e.equal);
  CubeMap naive(n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        std::copy_n(&rgb[(size_t(f * n + j) * w + i) * 3], 3, naive.at(f, i, j));
  double naiveInward;
  steps(naive, &e.naive_across, &naiveInward, &e.naive_equal);
  std::printf("[ measured ] %s: step across the edges %.3f, one step inward %.3f, equal across %.0f%%; unflipped: "
              "across %.3f, equal %.0f%%\n",
              std::filesystem::path(path).filename().c_str(), e.across, e.inward, 100 * e.equal, e.naive_across,
              100 * e.naive_equal);
  return e;
}
}  // namespace

// A real OpenEXR cube (envmap = cube, from openexr-images, box-downsized to 64^2 faces): read with our mapping, the
// picture is continuous across all twelve cube edges (a step across an edge is no larger than one inside a face);
// read unflipped it is not.
TEST(CubeLayouts, StageEnvCubeIsContinuousAcrossEveryEdge) {
  const EdgeSteps e = edgeStepsOfExrCube(test::dataMap("StageEnvCube_64.exr"));
  EXPECT_LT(e.across, e.inward);
  EXPECT_GT(e.naive_across, 2.0 * e.inward);
}

// The full-size original: OpenEXR puts the rim pixels' centres on the cube's edges (ImfEnvmap's 2 pif / (sof - 1) -
// 1), so a rendered OpenEXR cube repeats each edge on both faces: read correctly, the texels across every edge are
// the same. (Box-downsizing does not keep that repetition, so only the original shows it.)
TEST(CubeLayouts, FullSizeStageEnvCubeRepeatsEveryEdge) {
  ENVBAKE_FULL_SIZE_MAP(path, "StageEnvCube.exr");
  const EdgeSteps e = edgeStepsOfExrCube(path);
  EXPECT_GT(e.equal, 0.95) << "across " << e.across << " inward " << e.inward;
  EXPECT_LT(e.across, 0.1 * e.inward) << "across " << e.across << " inward " << e.inward;
  EXPECT_GT(e.naive_across, 2.0 * e.inward) << "naive " << e.naive_across << " ours " << e.across;
  EXPECT_LT(e.naive_equal, 0.5);
}

TEST(CubeLayouts, CubeToEquirectOfConstantIsConstant) {
  CubeMap cube(8);
  for (size_t k = 0; k < cube.rgb.size(); k += 3) cube.rgb[k] = 1.5f, cube.rgb[k + 1] = 0.25f, cube.rgb[k + 2] = 3.0f;
  const EquirectImage eq = cubeToEquirect(cube, 64);
  EXPECT_EQ(eq.width, 64);
  EXPECT_EQ(eq.height, 32);
  EXPECT_EQ(eq.yaw_deg, 0.0);
  for (size_t k = 0; k < eq.texels(); ++k) {
    EXPECT_NEAR(eq.rgb[3 * k], 1.5f, 1e-6);
    EXPECT_NEAR(eq.rgb[3 * k + 1], 0.25f, 1e-6);
    EXPECT_NEAR(eq.rgb[3 * k + 2], 3.0f, 1e-6);
  }
}

TEST(CubeLayouts, CubeToEquirectOfDirectionsGivesDirections) {
  const int n = 32, width = 128;
  const EquirectImage eq = cubeToEquirect(directionCube(n), width);
  const double cubeTexel = (kPi / 2) / n, eqTexel = kPi / eq.height;
  double worst = 0, sum = 0;
  for (int j = 0; j < eq.height; ++j)
    for (int i = 0; i < eq.width; ++i) {
      const Vec3 want = equirectDirection((i + 0.5) / eq.width, (j + 0.5) / eq.height);
      const float* p = eq.at(i, j);
      const Vec3 got = glm::normalize(Vec3(p[0], p[1], p[2]));
      const double ang = std::acos(std::clamp(glm::dot(got, want), -1.0, 1.0));
      worst = std::max(worst, ang);
      sum += ang;
    }
  const double mean = sum / eq.texels();
  RecordProperty("worst_rad", std::to_string(worst));
  RecordProperty("mean_rad", std::to_string(mean));
  EXPECT_LT(worst, cubeTexel + eqTexel) << "worst " << worst;
  EXPECT_LT(mean, 0.5 * (cubeTexel + eqTexel)) << "mean " << mean;
}

// The 4 x 4 points of a texel are weighted by sin theta (their share of solid angle): on a coarse equirect the
// weighted and the plain mean of a latitude-dependent cube differ by far more than the cube's texel.
TEST(CubeLayouts, CubeToEquirectWeightsItsPointsBySinTheta) {
  const int n = 256, width = 8, height = 4;
  const CubeMap cube = directionCube(n);  // green = y = cos theta
  const EquirectImage eq = cubeToEquirect(cube, width);
  for (int j = 0; j < height; ++j) {
    double num = 0, den = 0, plain = 0;
    for (int t = 0; t < 4; ++t) {
      const double theta = kPi * (j + (t + 0.5) / 4) / height;
      num += std::sin(theta) * std::cos(theta);
      den += std::sin(theta);
      plain += std::cos(theta) / 4;
    }
    for (int i = 0; i < width; ++i) {
      EXPECT_NEAR(eq.at(i, j)[1], num / den, 2.0 / n) << "row " << j;
      if (j == 0) {
        EXPECT_GT(std::fabs(eq.at(i, j)[1] - plain), 10.0 / n);
      }
    }
  }
}

// Resampling keeps the sphere integral of a smooth cube.
TEST(CubeLayouts, CubeToEquirectKeepsTheIntegral) {
  const int n = 32;
  CubeMap cube(n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 d = texelDir(f, i, j, n);
        const float v = float(1.0 + 0.5 * d.x + 0.3 * d.y - 0.2 * d.z + 0.4 * d.x * d.z);
        float* p = cube.at(f, i, j);
        p[0] = p[1] = p[2] = v;
      }
  const EquirectImage eq = cubeToEquirect(cube, 256);
  double e = 0;
  for (int j = 0; j < eq.height; ++j)
    for (int i = 0; i < eq.width; ++i) {
      const float* p = eq.at(i, j);
      e += luminance(p[0], p[1], p[2]) * equirectRowSolidAngle(j, eq.width, eq.height);
    }
  EXPECT_NEAR(e / cubeEnergy(cube), 1.0, 2e-3);
}
