#include "core/conventions.h"

#include <cmath>
// GLM's rotateY lives in an extension GLM calls experimental; its formula is ours, term for term.
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/rotate_vector.hpp>

namespace envbake {

std::string_view faceName(int face) {
  static constexpr std::array<std::string_view, 6> names{"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return names.at(face);
}
std::string_view faceFileSuffix(int face) {
  static constexpr std::array<std::string_view, 6> names{"px", "nx", "py", "ny", "pz", "nz"};
  return names.at(face);
}

Vec3 cubeDirection(int face, double a, double b) {
  switch (face) {
    case PX: return {1, -b, -a};
    case NX: return {-1, -b, a};
    case PY: return {a, 1, b};
    case NY: return {a, -1, -b};
    case PZ: return {a, -b, 1};
    default: return {-a, -b, -1};
  }
}

FaceCoord directionToFace(Vec3 d) {
  const double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  if (ax >= ay && ax >= az) {
    return d.x > 0 ? FaceCoord{PX, -d.z / ax, -d.y / ax} : FaceCoord{NX, d.z / ax, -d.y / ax};
  }
  if (ay >= az) {
    return d.y > 0 ? FaceCoord{PY, d.x / ay, d.z / ay} : FaceCoord{NY, d.x / ay, -d.z / ay};
  }
  return d.z > 0 ? FaceCoord{PZ, d.x / az, -d.y / az} : FaceCoord{NZ, -d.x / az, -d.y / az};
}

// A(x, y) = atan2(x y, sqrt(x^2 + y^2 + 1)) is the solid angle of the face rectangle [0, x] x [0, y].
static double cornerArea(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }

double faceRectSolidAngle(double x0, double y0, double x1, double y1) {
  return cornerArea(x0, y0) - cornerArea(x0, y1) - cornerArea(x1, y0) + cornerArea(x1, y1);
}

double cubeTexelSolidAngle(int i, int j, int n) {
  const double x0 = 2.0 * i / n - 1.0, x1 = 2.0 * (i + 1) / n - 1.0;
  const double y0 = 2.0 * j / n - 1.0, y1 = 2.0 * (j + 1) / n - 1.0;
  return faceRectSolidAngle(x0, y0, x1, y1);
}

// The same sums over a table of A at the (n + 1)^2 texel corners: one atan2 per corner instead of four per texel,
// and bit for bit cubeTexelSolidAngle (the same corner values, added in the same order).
std::vector<double> faceTexelSolidAngles(int n) {
  std::vector<double> corner(size_t(n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) corner[size_t(j) * (n + 1) + i] = cornerArea(2.0 * i / n - 1.0, 2.0 * j / n - 1.0);
  auto a = [&](int i, int j) { return corner[size_t(j) * (n + 1) + i]; };
  std::vector<double> omega(size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) omega[size_t(j) * n + i] = a(i, j) - a(i, j + 1) - a(i + 1, j) + a(i + 1, j + 1);
  return omega;
}

Vec3 equirectDirection(double u, double v) {
  const double theta = kPi * v, phi = 2.0 * kPi * u - kPi;
  return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

UV directionToEquirect(Vec3 d) {
  d = glm::normalize(d);
  double u = 0.5 + std::atan2(d.z, d.x) / (2.0 * kPi);
  if (u >= 1.0) u -= 1.0;
  return {u, std::acos(std::fmax(-1.0, std::fmin(1.0, d.y))) / kPi};
}

double equirectRowSolidAngle(int row, int width, int height) {
  return (2.0 * kPi / width) * (std::cos(kPi * row / height) - std::cos(kPi * (row + 1) / height));
}

// (x, y, z) -> (x cos p + z sin p, y, -x sin p + z cos p). The angle is psi pi / 180, not glm::radians (which
// multiplies by a rounded pi / 180 and can differ in the last bit).
Vec3 rotateY(Vec3 d, double psiDeg) { return glm::rotateY(d, psiDeg * kPi / 180.0); }

}  // namespace envbake
