// Float copies of the CONVENTIONS.md mappings for the kernels; prepended to every kernel file.
// The host's double-precision copy (host/conventions.cpp) is separate on purpose: tests compare the two.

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

// Index face * n * n + j * n + i of the cube texel a direction falls in; ties go to the earlier axis x, y, z.
inline int cube_texel_of(float3 d, int n) {
  float3 ad = fabs(d);
  int face;
  float a, b;
  if (ad.x >= ad.y && ad.x >= ad.z) {
    face = d.x > 0.0f ? 0 : 1;
    a = (d.x > 0.0f ? -d.z : d.z) / ad.x;
    b = -d.y / ad.x;
  } else if (ad.y >= ad.z) {
    face = d.y > 0.0f ? 2 : 3;
    a = d.x / ad.y;
    b = (d.y > 0.0f ? d.z : -d.z) / ad.y;
  } else {
    face = d.z > 0.0f ? 4 : 5;
    a = (d.z > 0.0f ? d.x : -d.x) / ad.z;
    b = -d.y / ad.z;
  }
  int i = clamp((int)floor((a + 1.0f) * 0.5f * n), 0, n - 1);
  int j = clamp((int)floor((b + 1.0f) * 0.5f * n), 0, n - 1);
  return (face * n + j) * n + i;
}

// Index j * w + i of the equirect texel holding direction d (need not be normalised). u_offset (turns) is added
// to u: the environment turned by yaw psi about +Y is looked up at u + psi / 360.
inline int equirect_texel_of(float3 d, int w, int h, float u_offset) {
  float u = 0.5f + atan2(d.z, d.x) * (0.5f / PI_F) + u_offset;
  float v = atan2(sqrt(d.x * d.x + d.z * d.z), d.y) * (1.0f / PI_F);
  u -= floor(u);
  int i = min((int)(u * w), w - 1);
  int j = clamp((int)(v * h), 0, h - 1);
  return j * w + i;
}

inline float luminance(float3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }
