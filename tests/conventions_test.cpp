// host/core/conventions.cpp against docs/conventions.md, entry by entry.
#include <gtest/gtest.h>

#include <cmath>

#include "core/conventions.h"

using namespace envbake;

namespace {
void expectVec(Vec3 a, Vec3 b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}
}  // namespace

TEST(Conventions, FaceDirectionTableEntries) {
  // +X (1, -b, -a)   -X (-1, -b, a)   +Y (a, 1, b)   -Y (a, -1, -b)   +Z (a, -b, 1)   -Z (-a, -b, -1)
  const double a = 0.3, b = -0.7;
  expectVec(cubeDirection(PX, a, b), {1, -b, -a});
  expectVec(cubeDirection(NX, a, b), {-1, -b, a});
  expectVec(cubeDirection(PY, a, b), {a, 1, b});
  expectVec(cubeDirection(NY, a, b), {a, -1, -b});
  expectVec(cubeDirection(PZ, a, b), {a, -b, 1});
  expectVec(cubeDirection(NZ, a, b), {-a, -b, -1});
  // Texel (0, 0) of a 4x4 face is the top-left: a = b = -0.75.
  EXPECT_DOUBLE_EQ(texelCoord(0, 4), -0.75);
  EXPECT_DOUBLE_EQ(texelCoord(3, 4), 0.75);
  // Row 0 of the side faces looks up, of +Y looks toward -Z, of -Y toward +Z.
  EXPECT_GT(cubeDirection(PX, 0, texelCoord(0, 4)).y, 0);
  EXPECT_LT(cubeDirection(PY, 0, texelCoord(0, 4)).z, 0);
  EXPECT_GT(cubeDirection(NY, 0, texelCoord(0, 4)).z, 0);
  EXPECT_EQ(faceName(PX), "+X");
  EXPECT_EQ(faceName(NZ), "-Z");
  EXPECT_EQ(faceFileSuffix(NY), "ny");
}

TEST(Conventions, DirectionToFaceRoundTrips) {
  for (int f = 0; f < 6; ++f)
    for (double a : {-0.99, -0.5, 0.0, 0.31, 0.99})
      for (double b : {-0.99, -0.2, 0.0, 0.5, 0.99}) {
        const FaceCoord fc = directionToFace(3.7 * cubeDirection(f, a, b));
        EXPECT_EQ(fc.face, f);
        EXPECT_NEAR(fc.a, a, 1e-12);
        EXPECT_NEAR(fc.b, b, 1e-12);
      }
}

TEST(Conventions, EquirectAxesAndRoundTrips) {
  expectVec(equirectDirection(0.5, 0.5), {1, 0, 0});
  expectVec(equirectDirection(0.75, 0.5), {0, 0, 1});
  expectVec(equirectDirection(0.25, 0.5), {0, 0, -1});
  expectVec(equirectDirection(0.0, 0.5), {-1, 0, 0});
  EXPECT_NEAR(equirectDirection(0.3, 0.0).y, 1.0, 1e-12);
  EXPECT_NEAR(equirectDirection(0.3, 1.0).y, -1.0, 1e-12);
  for (double u = 0.01; u < 1.0; u += 0.07)
    for (double v = 0.02; v < 1.0; v += 0.09) {
      const UV uv = directionToEquirect(equirectDirection(u, v));
      EXPECT_NEAR(uv.u, u, 1e-12);
      EXPECT_NEAR(uv.v, v, 1e-12);
    }
}

TEST(Conventions, CubeTexelSolidAnglesSumToAFace) {
  for (int n : {1, 2, 7, 64, 256}) {
    double sum = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) sum += cubeTexelSolidAngle(i, j, n);
    EXPECT_NEAR(sum, 4.0 * kPi / 6.0, 1e-9) << n;
  }
  // Corner texels hold 0.37 and centre texels 1.91 of the mean 4 pi / (6 N^2): why the exact formula is used.
  const double mean = 4.0 * kPi / (6.0 * 256 * 256);
  EXPECT_NEAR(cubeTexelSolidAngle(0, 0, 256) / mean, 1.0 / (std::sqrt(27.0) * kPi / 6.0), 0.01);
  EXPECT_NEAR(cubeTexelSolidAngle(128, 128, 256) / mean, 6.0 / kPi, 0.01);
}

TEST(Conventions, FaceTexelSolidAnglesAreCubeTexelSolidAnglesBitForBit) {
  for (int n : {1, 2, 7, 64, 257}) {
    const std::vector<double> omega = faceTexelSolidAngles(n);
    ASSERT_EQ(omega.size(), size_t(n) * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) ASSERT_EQ(omega[size_t(j) * n + i], cubeTexelSolidAngle(i, j, n)) << n << " " << i << " " << j;
  }
}

TEST(Conventions, EquirectRowSolidAnglesSumToTheSphere) {
  for (auto [w, h] : {std::pair{8, 4}, {1000, 500}, {1024, 512}, {7, 3}}) {
    double sum = 0;
    for (int j = 0; j < h; ++j) sum += w * equirectRowSolidAngle(j, w, h);
    EXPECT_NEAR(sum, 4.0 * kPi, 1e-9) << w << "x" << h;
  }
}

TEST(Conventions, RotationAboutYTurnsZTowardX) {
  expectVec(rotateY({0, 0, 1}, 90), {1, 0, 0});
  expectVec(rotateY({1, 0, 0}, 90), {0, 0, -1});
  expectVec(rotateY({0, 1, 0}, 33), {0, 1, 0});
  // Equirect view: a feature at phi moves to phi - psi.
  const UV uv = directionToEquirect(rotateY(equirectDirection(0.6, 0.4), 36));
  EXPECT_NEAR(uv.u, 0.5, 1e-12);
  EXPECT_NEAR(uv.v, 0.4, 1e-12);
}

TEST(Conventions, Luminance) { EXPECT_DOUBLE_EQ(luminance(1, 1, 1), 1.0); }
