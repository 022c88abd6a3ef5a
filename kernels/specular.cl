// The GGX-prefiltered specular levels (split-sum, n = v = R; docs/conventions.md):
//
//   value(R) = integral L(l) w(R.l) dl / integral w(R.l) dl,   w(c) = D(h) max(0, c),
//   (n.h)^2 = (1 + c) / 2, so D = alpha^2 / (pi t^2) with t = (1 - c) / 2 + alpha^2 (1 + c) / 2.
//
// The environment arrives in two parts (host/stages/bright_texels.h): a smooth remainder, as a cube pyramid, and the
// few brightest texels as points with their energy (radiance times exact solid angle). The points are summed
// exactly for every output texel (bright_sum); the remainder is integrated by one of two methods:
//
// - specular_fis: filtered importance sampling (Krivanek & Colbert 2008). A host-built table holds the GGX
//   draws l in the frame n = +z with 0.5 log2(omega_s), omega_s = 1 / (N pdf(l)) the solid angle a draw stands
//   for. Each draw reads the pyramid trilinearly at lod = 0.5 log2(omega_s / omega_p) + bias, where omega_p is
//   the exact solid-angle density of a base texel where the draw lands: (2 / N0)^2 (1 + a^2 + b^2)^(-3/2) =
//   (2 / Nb)^2 m^3 for a unit direction whose largest component is m (Nb the pyramid's base face size). The ratio sum(L n.l) / sum(n.l) estimates
//   integral L w / integral w (pdf = D / 4).
// - specular_quadrature: deterministic quadrature over every texel of one pyramid level, weighted by w and the
//   texel's exact solid angle (host table), normalised by the same sum: exact for a constant map.
//
// Pyramid faces carry a one-texel border copied from the neighbouring faces, so bilinear reads cross face
// edges without a seam.

// Face and face coordinates of a direction (the inverse of cube_direction); ties go to x, then y.
inline int direction_to_face(float3 d, float* a, float* b, float* m) {
  const float3 ad = fabs(d);
  if (ad.x >= ad.y && ad.x >= ad.z) {
    *m = ad.x;
    *b = -d.y / ad.x;
    *a = d.x > 0.0f ? -d.z / ad.x : d.z / ad.x;
    return d.x > 0.0f ? 0 : 1;
  }
  if (ad.y >= ad.z) {
    *m = ad.y;
    *a = d.x / ad.y;
    *b = d.y > 0.0f ? d.z / ad.y : -d.z / ad.y;
    return d.y > 0.0f ? 2 : 3;
  }
  *m = ad.z;
  *b = -d.y / ad.z;
  *a = d.z > 0.0f ? d.x / ad.z : -d.x / ad.z;
  return d.z > 0.0f ? 4 : 5;
}

// Bilinear read of face coordinates (a, b) from a bordered pyramid level of face size np.
inline float3 read_level(global const float4* pyr, int offset, int np, int face, float a, float b) {
  const int stride = np + 2;
  const float x = (a + 1.0f) * 0.5f * np + 0.5f, y = (b + 1.0f) * 0.5f * np + 0.5f;
  const int x0 = min((int)x, np), y0 = min((int)y, np);
  const float fx = x - x0, fy = y - y0;
  global const float4* p = pyr + offset + (face * stride + y0) * stride + x0;
  const float3 top = mix(p[0].xyz, p[1].xyz, fx), bottom = mix(p[stride].xyz, p[stride + 1].xyz, fx);
  return mix(top, bottom, fy);
}

// The texel of a bordered pyramid level of face size np that face coordinates (a, b) fall in.
inline float3 read_texel(global const float4* pyr, int offset, int np, int face, float a, float b) {
  const int stride = np + 2;
  const int x = clamp((int)((a + 1.0f) * 0.5f * np), 0, np - 1), y = clamp((int)((b + 1.0f) * 0.5f * np), 0, np - 1);
  return pyr[offset + (face * stride + y + 1) * stride + x + 1].xyz;
}

// sum over bright texels of energy * c / t^2 (the lobe without its constant alpha^2 / pi), each texel a point at its
// centre where the lobe is resolved by it. Where it is not (alpha < 4 rho, rho = du.w its angular half-diagonal) and
// the texel lies within 17 rho of r, the point is replaced by the lobe's mean over the texel's area: an m x m grid of
// directions dir + s du + t dv, s, t in (-1, 1), m = ceil(16 rho / max(alpha, theta - rho)) (at most 16; theta the
// angle from r to the centre), so the grid's step is at most 1/8 of the lobe's scale there, as in the CPU
// reference (host/reference/specular.cpp). 1 - c = |r - l|^2 / 2 (c itself is too coarse in float next to 1 for
// such lobes). The texel's solid angle is about uniform over that grid.
inline float bright_lobe(float3 r, float3 l, float a2) {
  const float3 e = r - l;
  const float omc = 0.5f * dot(e, e), c = 1.0f - omc;
  if (c <= 0.0f) return 0.0f;
  const float t = 0.5f * omc + 0.5f * a2 * (1.0f + c);
  return c / (t * t);
}

inline float3 bright_sum(float3 r, global const float4* dir, global const float4* energy, global const float4* du,
                         global const float4* dv, int count, float a2) {
  float3 acc = (float3)(0.0f);
  for (int k = 0; k < count; ++k) {
    const float c = dot(r, dir[k].xyz);
    const float rho = du[k].w, reach = 17.0f * rho;
    if (a2 < 16.0f * rho * rho && c > 1.0f - 0.5f * reach * reach) {
      const float3 d = dir[k].xyz, u = du[k].xyz, v = dv[k].xyz;
      const float scale = fmax(sqrt(a2), length(r - d) - rho);
      const int m = clamp((int)ceil(16.0f * rho / scale), 1, 16);
      float s = 0.0f;
      for (int y = 0; y < m; ++y)
        for (int x = 0; x < m; ++x) {
          const float sx = (2.0f * x + 1.0f) / m - 1.0f, sy = (2.0f * y + 1.0f) / m - 1.0f;
          s += bright_lobe(r, normalize(d + sx * u + sy * v), a2);
        }
      acc += energy[k].xyz * (s / (float)(m * m));
      continue;
    }
    if (c <= 0.0f) continue;
    const float t = 0.5f * (1.0f - c) + 0.5f * a2 * (1.0f + c);
    acc += energy[k].xyz * (c / (t * t));
  }
  return acc;
}

inline float3 texel_direction(int face, int i, int j, int n) {
  return normalize(cube_direction(face, 2.0f * (i + 0.5f) / n - 1.0f, 2.0f * (j + 0.5f) / n - 1.0f));
}

kernel void specular_fis(global const float4* pyr, global const int* offsets, int levels, global const float4* samples,
                         int count, float lod_offset, global const float4* bright_dir,
                         global const float4* bright_energy, global const float4* bright_du,
                         global const float4* bright_dv, int bright_count, float a2, float bright_scale, int n,
                         int nearest_base, global float4* dst) {
  const int i = get_global_id(0), j = get_global_id(1), face = get_global_id(2);
  if (i >= n || j >= n) return;
  const float3 r = texel_direction(face, i, j, n);
  // A frame around r that turns smoothly with it everywhere except at the poles (r = +-Y, never a texel centre):
  // tx = normalize(Y x r). A frame with a seam (such as Duff et al.'s, which flips at z = 0) would turn the draw
  // pattern abruptly there and leave a visible line.
  const float3 up = fabs(r.y) < 0.99999f ? (float3)(0.0f, 1.0f, 0.0f) : (float3)(1.0f, 0.0f, 0.0f);
  const float3 tx = normalize(cross(up, r)), ty = cross(r, tx);
  float3 sum = (float3)(0.0f);
  float wsum = 0.0f;
  const float top = (float)(levels - 1);
  for (int s = 0; s < count; ++s) {
    const float4 l = samples[s];
    const float3 d = l.x * tx + l.y * ty + l.z * r;
    float a, b, m;
    const int f = direction_to_face(d, &a, &b, &m);
    const float lod = clamp(l.w + lod_offset - 1.5f * native_log2(m), 0.0f, top);
    const int l0 = min((int)lod, levels - 2 < 0 ? 0 : levels - 2);
    const float fl = levels > 1 ? lod - l0 : 0.0f;
    // A lobe narrower than a base texel (nearest_base) reads the base's texels as the constant patches they are: a
    // bilinear read would be another function of the map than the one the lobe integrates (the reference's).
    float3 v = nearest_base && lod == 0.0f ? read_texel(pyr, offsets[0], offsets[levels], f, a, b)
                                           : read_level(pyr, offsets[l0], offsets[levels + l0], f, a, b);
    if (fl > 0.0f) v = mix(v, read_level(pyr, offsets[l0 + 1], offsets[levels + l0 + 1], f, a, b), fl);
    sum += v * l.z;
    wsum += l.z;
  }
  float3 val = wsum > 0.0f ? sum / wsum : (float3)(0.0f);
  if (bright_count > 0) val += bright_scale * bright_sum(r, bright_dir, bright_energy, bright_du, bright_dv, bright_count, a2);
  dst[(face * n + j) * n + i] = (float4)(val, 0.0f);
}

kernel void specular_quadrature(global const float4* pyr, int offset, int np, global const float4* texels,
                                global const float4* bright_dir, global const float4* bright_energy,
                                global const float4* bright_du, global const float4* bright_dv, int bright_count,
                                float a2, int n, global float4* dst) {
  const int i = get_global_id(0), j = get_global_id(1), face = get_global_id(2);
  if (i >= n || j >= n) return;
  const float3 r = texel_direction(face, i, j, n);
  const int stride = np + 2;
  float3 num = (float3)(0.0f);
  float den = 0.0f;
  int t = 0;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < np; ++y) {
      global const float4* row = pyr + offset + (f * stride + y + 1) * stride + 1;
      for (int x = 0; x < np; ++x, ++t) {
        const float4 d = texels[t];
        const float c = dot(r, d.xyz);
        if (c <= 0.0f) continue;
        const float q = 0.5f * (1.0f - c) + 0.5f * a2 * (1.0f + c);
        const float w = d.w * c / (q * q);
        num += w * row[x].xyz;
        den += w;
      }
    }
  if (bright_count > 0) num += bright_sum(r, bright_dir, bright_energy, bright_du, bright_dv, bright_count, a2);
  const float3 val = den > 0.0f ? num / den : (float3)(0.0f);
  dst[(face * n + j) * n + i] = (float4)(val, 0.0f);
}
