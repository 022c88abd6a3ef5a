// The fixed definitions of docs/conventions.md, in double precision: directions of equirect and cube
// texels, their exact solid angles, luminance and the rotation about +Y. Used by the host drivers and by the
// CPU reference; the kernels carry their own float copy (kernels/conventions.cl), so tests that compare the two
// compare independent code.
#pragma once
#include <array>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <string_view>
#include <vector>

namespace envbake {

// Directions are GLM double vectors, with GLM's dot, normalize and length (glm/geometric.hpp). GLM's normalize
// is v * (1 / sqrt(dot(v, v))) and its dot (x x' + y y') + z z': the roundings of the hand-written versions they
// replaced. A default-constructed dvec3 is uninitialised (GLM's default): write Vec3(0) for zero.
using Vec3 = glm::dvec3;

constexpr double kPi = 3.14159265358979323846;

// Faces in the order +X, -X, +Y, -Y, +Z, -Z.
enum Face : int { PX = 0, NX, PY, NY, PZ, NZ };
std::string_view faceName(int face);       // "+X" ... "-Z"
std::string_view faceFileSuffix(int face);  // "px" ... "nz"

// Unnormalised direction of face coordinates (a, b) in [-1, 1]^2 (a grows with the column, b with the row).
Vec3 cubeDirection(int face, double a, double b);
// Face coordinates of texel centre (i, j) of an N x N face.
inline double texelCoord(int i, int n) { return 2.0 * (i + 0.5) / n - 1.0; }
// The face a direction falls on and its face coordinates; ties go to the earlier axis x, y, z.
struct FaceCoord {
  int face;
  double a, b;
};
FaceCoord directionToFace(Vec3 d);
// Exact solid angle of the face rectangle [x0, x1] x [y0, y1] (face coordinates).
double faceRectSolidAngle(double x0, double y0, double x1, double y1);
double cubeTexelSolidAngle(int i, int j, int n);
// cubeTexelSolidAngle of every texel of a face (the same on all six), row-major: omega[j * n + i].
std::vector<double> faceTexelSolidAngles(int n);

// Equirect (lat-long), row 0 at the top: theta = pi v, phi = 2 pi u - pi.
Vec3 equirectDirection(double u, double v);
struct UV {
  double u, v;
};
UV directionToEquirect(Vec3 d);  // u in [0, 1), v in [0, 1]
double equirectRowSolidAngle(int row, int width, int height);

// Rotation of the environment by psi degrees about +Y, right-handed: +Z turns toward +X.
// A feature at direction d of the source appears at rotateY(d, psi).
Vec3 rotateY(Vec3 d, double psiDeg);

inline double luminance(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }

}  // namespace envbake
