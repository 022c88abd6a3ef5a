// Float copies of the docs/conventions.md mappings for the kernels; prepended to every kernel file.
// The host's double-precision copy (host/core/conventions.cpp) is separate on purpose: tests compare the two.

#define PI_F 3.14159265358979323846f

// Unnormalised direction of face coordinates (a, b) in [-1, 1]^2; faces +X, -X, +Y, -Y, +Z, -Z.
inline float3 cube_direction(int face, float a, float b) {
  switch (face) {
    case 0: return (float3)(1.0f, -b, -a);
    case 1: return (float3)(-1.0f, -b, a);
    case 2: return (float3)(a, 1.0f, b);
    case 3: return (float3)(a, -1.0f, -b);
    case 4: return (float3)(a, -b, 1.0f);
    default: return (float3)(-a, -b, -1.0f);
  }
}
