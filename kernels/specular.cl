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
// The loops over draws, texels and bright texels run 16 at a time in float16 lanes (specular_fis_lanes,
// specular_quadrature, bright_sum_lanes), which PoCL compiles to AVX-512; it vectorised none of the one-at-a-time
// loops. specular_fis keeps one draw at a time for the narrow levels that read texels as they are.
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

// The sum of a float16's lanes, pairwise.
inline float lane_sum(float16 v) {
  const float8 a = v.lo + v.hi;
  const float4 b = a.lo + a.hi;
  const float2 c = b.lo + b.hi;
  return c.x + c.y;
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

// One bright texel's lobe mean over its area (the m x m grid above), where the lobe does not resolve it.
inline float3 bright_near(float3 r, float3 d, float3 u, float3 v, float rho, float3 energy, float a2) {
  const float scale = fmax(sqrt(a2), length(r - d) - rho);
  const int m = clamp((int)ceil(16.0f * rho / scale), 1, 16);
  float s = 0.0f;
  for (int y = 0; y < m; ++y)
    for (int x = 0; x < m; ++x) {
      const float sx = (2.0f * x + 1.0f) / m - 1.0f, sy = (2.0f * y + 1.0f) / m - 1.0f;
      s += bright_lobe(r, normalize(d + sx * u + sy * v), a2);
    }
  return energy * (s / (float)(m * m));
}

inline float3 bright_sum(float3 r, global const float4* dir, global const float4* energy, global const float4* du,
                         global const float4* dv, int count, float a2) {
  float3 acc = (float3)(0.0f);
  for (int k = 0; k < count; ++k) {
    const float c = dot(r, dir[k].xyz);
    const float rho = du[k].w, reach = 17.0f * rho;
    if (a2 < 16.0f * rho * rho && c > 1.0f - 0.5f * reach * reach) {
      acc += bright_near(r, dir[k].xyz, du[k].xyz, dv[k].xyz, rho, energy[k].xyz, a2);
      continue;
    }
    if (c <= 0.0f) continue;
    const float t = 0.5f * (1.0f - c) + 0.5f * a2 * (1.0f + c);
    acc += energy[k].xyz * (c / (t * t));
  }
  return acc;
}

// bright_sum, 16 bright texels at a time in float16 lanes: the host's table holds them as 7 planes of `lanes` floats
// (a multiple of 16; padding has energy 0 and rho 0): direction x, y, z, energy r, g, b, and rho. A lane whose texel
// the lobe does not resolve takes bright_near, one texel at a time, from the float4 arrays.
inline float3 bright_sum_lanes(float3 r, global const float* table, int lanes, global const float4* dir,
                               global const float4* energy, global const float4* du, global const float4* dv,
                               float a2) {
  float16 sr = (float16)(0.0f), sg = (float16)(0.0f), sb = (float16)(0.0f);
  float3 acc = (float3)(0.0f);
  for (int t = 0; t < lanes; t += 16) {
    const float16 c = r.x * vload16(0, table + t) + r.y * vload16(0, table + lanes + t) +
                      r.z * vload16(0, table + 2 * lanes + t);
    const float16 rho = vload16(0, table + 6 * lanes + t), reach = 17.0f * rho;
    const int16 near = a2 < 16.0f * rho * rho && c > 1.0f - 0.5f * reach * reach;
    const float16 q = 0.5f * (1.0f - c) + 0.5f * a2 * (1.0f + c);
    const float16 w = select((float16)(0.0f), c / (q * q), c > 0.0f && !near);
    sr += w * vload16(0, table + 3 * lanes + t);
    sg += w * vload16(0, table + 4 * lanes + t);
    sb += w * vload16(0, table + 5 * lanes + t);
    if (any(near)) {
      int flags[16];
      vstore16(near, 0, flags);
      for (int k = 0; k < 16; ++k)
        if (flags[k]) acc += bright_near(r, dir[t + k].xyz, du[t + k].xyz, dv[t + k].xyz, du[t + k].w, energy[t + k].xyz, a2);
    }
  }
  return acc + (float3)(lane_sum(sr), lane_sum(sg), lane_sum(sb));
}

// The equirect texel that a draw falls in (docs/conventions.md), for FIS reads of the source's own texels, in the
// source's frame: world directions turned back by the yaw (UNYAW as in kernels/resample.cl).
//
// specular_fis's frame at R = (theta, phi) is tx = -e_phi, ty = -e_theta, so to second order a draw l lands at
//   theta_d = theta - l.y + (l.x^2 / 2) cot theta,   phi_d = phi - (l.x / sin theta) (1 + l.y cot theta).
// Every draw read here has |l.x|, |l.y| <= reach (the host's bound), and the rest is then within
// (w / 2 pi) (reach / sin theta)^3 texels (measured against the exact angles). Where that is at most 1/50 of a
// texel, these few multiply-adds place the draw (no inverse trigonometric function: on PoCL they cost more than the
// rest of the draw). Nearer the poles the draw's own angles are taken (fast_atan2, within 1e-6 rad). So a draw lands
// in the texel its direction is in, except within 1/50 of a texel of an edge.
struct EquirectFrame {
  float u, v, inv_st, cot;  // R's column and row in texel units, 1 / sin theta, cot theta
  int near_pole;
};

inline struct EquirectFrame equirect_frame(float3 r, float yaw_cos, float yaw_sin, int w, int h, float reach) {
  const float x = yaw_cos * r.x - yaw_sin * r.z, z = yaw_sin * r.x + yaw_cos * r.z, st = sqrt(x * x + z * z);
  struct EquirectFrame f;
  f.u = (atan2(z, x) + PI_F) * (w / (2.0f * PI_F));
  f.v = atan2(st, r.y) * (h / PI_F);
  f.inv_st = 1.0f / st;
  f.cot = r.y / st;
  const float q = reach / st;
  f.near_pole = (w / (2.0f * PI_F)) * q * q * q > 0.02f;
  return f;
}

inline int equirect_texel(float4 l, float3 d, struct EquirectFrame f, const int at_pole, int w, int h, float yaw_cos,
                          float yaw_sin) {
  float u, v;
  if (at_pole) {
    const float x = yaw_cos * d.x - yaw_sin * d.z, z = yaw_sin * d.x + yaw_cos * d.z;
    u = (fast_atan2(z, x) + PI_F) * (w / (2.0f * PI_F));
    v = fast_atan2(sqrt(x * x + z * z), d.y) * (h / PI_F);
  } else {
    u = f.u - (w / (2.0f * PI_F)) * l.x * f.inv_st * (1.0f + l.y * f.cot);
    v = f.v + (h / PI_F) * (0.5f * l.x * l.x * f.cot - l.y);
  }
  // One wrap covers every draw of a texel off the poles; the clamp keeps the read inside the image for the pole
  // texels, which specular_fis computes too (specular_fis_pole rewrites them) and where u may be far off or NaN.
  int i = (int)floor(u);
  i = clamp(i < 0 ? i + w : (i >= w ? i - w : i), 0, w - 1);
  return clamp((int)v, 0, h - 1) * w + i;
}

inline float3 texel_direction(int face, int i, int j, int n) {
  return normalize(cube_direction(face, 2.0f * (i + 0.5f) / n - 1.0f, 2.0f * (j + 0.5f) / n - 1.0f));
}

// How a draw at lod 0 reads the environment (specular_fis): the pyramid's base, bilinearly or as texels, or the
// equirect source's own texels, placed by the series (specular_fis) or, next to a pole, by the draw's angles
// (specular_fis_pole). Values of the host's enum BaseRead.
enum BaseRead { READ_BILINEAR, READ_BASE_TEXELS, READ_SOURCE_TEXELS };

struct FisEnvironment {
  global const float4* pyr;
  global const int* offsets;
  int levels;
  global const float* src_rem;
  int sw, sh;
  float yaw_cos, yaw_sin;
};

// The sum over the draws of L(l) n.l, and of n.l in .w. at_pole is a constant at each call: specular_fis and
// specular_fis_pole each hold one loop (a per-texel choice between two loops in one kernel cost PoCL 1.3 to 1.4 times
// the draws, measured).
inline float4 fis_draws(const struct FisEnvironment e, global const float4* samples, int count, float lod_offset,
                        float3 r, float3 tx, float3 ty, struct EquirectFrame ef, int base_read, const int at_pole) {
  float3 sum = (float3)(0.0f);
  float wsum = 0.0f;
  const float top = (float)(e.levels - 1);
  for (int s = 0; s < count; ++s) {
    const float4 l = samples[s];
    const float3 d = l.x * tx + l.y * ty + l.z * r;
    float a, b, m;
    const int f = direction_to_face(d, &a, &b, &m);
    const float lod = clamp(l.w + lod_offset - 1.5f * native_log2(m), 0.0f, top);
    const int l0 = min((int)lod, e.levels - 2 < 0 ? 0 : e.levels - 2);
    const float fl = e.levels > 1 ? lod - l0 : 0.0f;
    float3 v;
    if (base_read >= READ_SOURCE_TEXELS && lod == 0.0f)
      v = vload3(equirect_texel(l, d, ef, at_pole, e.sw, e.sh, e.yaw_cos, e.yaw_sin), e.src_rem);
    else if (base_read == READ_BASE_TEXELS && lod == 0.0f) v = read_texel(e.pyr, e.offsets[0], e.offsets[e.levels], f, a, b);
    else v = read_level(e.pyr, e.offsets[l0], e.offsets[e.levels + l0], f, a, b);
    if (fl > 0.0f) v = mix(v, read_level(e.pyr, e.offsets[l0 + 1], e.offsets[e.levels + l0 + 1], f, a, b), fl);
    sum += v * l.z;
    wsum += l.z;
  }
  return (float4)(sum, wsum);
}

// One output texel of FIS: the draws, then the bright texels. At the pole (specular_fis_pole) it returns early,
// writing nothing, for a texel that is not near one.
inline void fis_texel(global const float4* pyr, global const int* offsets, int levels, global const float4* samples,
                      int count, float lod_offset, global const float4* bright_dir, global const float4* bright_energy,
                      global const float4* bright_du, global const float4* bright_dv, int bright_count, float a2,
                      float bright_scale, int n, int base_read, global const float* src_rem, int sw, int sh,
                      float yaw_cos, float yaw_sin, float reach, global float4* dst, const int at_pole) {
  const int i = get_global_id(0), j = get_global_id(1), face = get_global_id(2);
  if (i >= n || j >= n) return;
  const float3 r = texel_direction(face, i, j, n);
  struct EquirectFrame ef = {0.0f, 0.0f, 0.0f, 0.0f, 0};
  if (base_read >= READ_SOURCE_TEXELS) {
    ef = equirect_frame(r, yaw_cos, yaw_sin, sw, sh, reach);
    if (at_pole && !ef.near_pole) return;
  }
  // A frame around r that turns smoothly with it everywhere except at the poles (r = +-Y, never a texel centre):
  // tx = normalize(Y x r). A frame with a seam (such as Duff et al.'s, which flips at z = 0) would turn the draw
  // pattern abruptly there and leave a visible line.
  const float3 up = fabs(r.y) < 0.99999f ? (float3)(0.0f, 1.0f, 0.0f) : (float3)(1.0f, 0.0f, 0.0f);
  const float3 tx = normalize(cross(up, r)), ty = cross(r, tx);
  const struct FisEnvironment e = {pyr, offsets, levels, src_rem, sw, sh, yaw_cos, yaw_sin};
  const float4 acc = fis_draws(e, samples, count, lod_offset, r, tx, ty, ef, base_read, at_pole);
  float3 val = acc.w > 0.0f ? acc.xyz / acc.w : (float3)(0.0f);
  if (bright_count > 0) val += bright_scale * bright_sum(r, bright_dir, bright_energy, bright_du, bright_dv, bright_count, a2);
  dst[(face * n + j) * n + i] = (float4)(val, 0.0f);
}

// Each lane's bilinear read position on pyramid level lv (face size nb >> lv: the pyramid halves down to 1): the
// first of its four texels within the level, and the blend weights.
// log2(m) for the major-axis coordinate m of a unit direction, 1/sqrt(3) <= m <= 1: a degree-5 polynomial fitted on
// [0.57, 1] (Chebyshev, within 9e-6 of log2 there, an lod error below 1.4e-5). PoCL runs native_log2 on float16
// through its full-precision log2 (3.8% of a bake's samples under perf).
inline float16 lane_log2_major(float16 m) {
  const float16 x = clamp(m, 0.57f, 1.0f);
  return -3.69482663f + x * (9.4883001f + x * (-12.39091291f + x * (10.71094078f + x * (-5.1715227f + x * 1.0580283f))));
}

inline void lane_texel(float16 a, float16 b, int16 f, int16 lv, int nb, int* at, float* fx, float* fy, int* stride) {
  const int16 np = (int16)(nb) >> lv;
  const float16 npf = convert_float16(np);
  const float16 x = (a + 1.0f) * 0.5f * npf + 0.5f, y = (b + 1.0f) * 0.5f * npf + 0.5f;
  const int16 x0 = min(convert_int16(x), np), y0 = min(convert_int16(y), np), s = np + 2;
  vstore16(x - convert_float16(x0), 0, fx);
  vstore16(y - convert_float16(y0), 0, fy);
  vstore16(s, 0, stride);
  vstore16((f * s + y0) * s + x0, 0, at);
}

inline float4 lane_bilinear(global const float4* p, int stride, float fx, float fy) {
  return mix(mix(p[0], p[1], fx), mix(p[stride], p[stride + 1], fx), fy);
}

// fis_draws for READ_BILINEAR, 16 draws at a time: each draw's direction, face, face coordinates, lod and bilinear
// addresses in float16 / int16 lanes (AVX-512 on PoCL, where the one-draw loop was not vectorised), then each lane's
// texels read and blended as float4. The host's table holds the draws as 5 planes of `count` floats (a multiple of
// 16): l.x, l.y, l.z, 0.5 log2(omega_s), and the draw's weight n.l (0 for padding, whose l is (0, 0, 1)).
inline float4 fis_draws_lanes(global const float4* pyr, global const int* offsets, int levels,
                              global const float* table, int count, float lod_offset, float3 r, float3 tx,
                              float3 ty) {
  float4 sum = (float4)(0.0f);
  float wsum = 0.0f;
  const float top = (float)(levels - 1);
  const int second = levels - 2 < 0 ? 0 : levels - 2, nb = offsets[levels];
  for (int t = 0; t < count; t += 16) {
    const float16 lx = vload16(0, table + t), ly = vload16(0, table + count + t), lz = vload16(0, table + 2 * count + t);
    const float16 dx = lx * tx.x + ly * ty.x + lz * r.x, dy = lx * tx.y + ly * ty.y + lz * r.y,
                  dz = lx * tx.z + ly * ty.z + lz * r.z;
    const float16 ax = fabs(dx), ay = fabs(dy), az = fabs(dz);
    // direction_to_face in lanes: ties go to x, then y.
    const int16 on_x = ax >= ay && ax >= az, on_y = !on_x && ay >= az;
    const float16 m = select(select(az, ay, on_y), ax, on_x);
    const float16 ua = select(select(select(-dx, dx, dz > 0.0f), dx, on_y), select(dz, -dz, dx > 0.0f), on_x);
    const float16 ub = select(select(-dy, select(-dz, dz, dy > 0.0f), on_y), -dy, on_x);
    const float16 a = ua / m, b = ub / m;
    const int16 f = select(select(select((int16)(5), (int16)(4), dz > 0.0f), select((int16)(3), (int16)(2), dy > 0.0f), on_y),
                           select((int16)(1), (int16)(0), dx > 0.0f), on_x);
    const float16 lod = clamp(vload16(0, table + 3 * count + t) + lod_offset - 1.5f * lane_log2_major(m), 0.0f, top);
    const int16 l0 = min(convert_int16(lod), (int16)(second)), l1 = min(l0 + 1, (int16)(levels - 1));
    int lv[16], i0[16], s0[16], i1[16], s1[16];
    float fx0[16], fy0[16], fx1[16], fy1[16], fl[16], wt[16];
    vstore16(l0, 0, lv);
    vstore16(levels > 1 ? lod - convert_float16(l0) : (float16)(0.0f), 0, fl);
    vstore16(vload16(0, table + 4 * count + t), 0, wt);
    lane_texel(a, b, f, l0, nb, i0, fx0, fy0, s0);
    lane_texel(a, b, f, l1, nb, i1, fx1, fy1, s1);
    for (int k = 0; k < 16; ++k) {
      float4 v = lane_bilinear(pyr + offsets[lv[k]] + i0[k], s0[k], fx0[k], fy0[k]);
      if (fl[k] > 0.0f) v = mix(v, lane_bilinear(pyr + offsets[lv[k] + 1] + i1[k], s1[k], fx1[k], fy1[k]), fl[k]);
      sum += v * wt[k];
      wsum += wt[k];
    }
  }
  return (float4)(sum.xyz, wsum);
}

kernel void specular_fis_lanes(global const float4* pyr, global const int* offsets, int levels,
                               global const float* table, int count, float lod_offset,
                               global const float4* bright_dir, global const float4* bright_energy,
                               global const float4* bright_du, global const float4* bright_dv, int bright_count,
                               float a2, float bright_scale, int n, global const float* bright_lanes,
                               int bright_lane_count, global float4* dst) {
  const int i = get_global_id(0), j = get_global_id(1), face = get_global_id(2);
  if (i >= n || j >= n) return;
  const float3 r = texel_direction(face, i, j, n);
  const float3 up = fabs(r.y) < 0.99999f ? (float3)(0.0f, 1.0f, 0.0f) : (float3)(1.0f, 0.0f, 0.0f);
  const float3 tx = normalize(cross(up, r)), ty = cross(r, tx);
  const float4 acc = fis_draws_lanes(pyr, offsets, levels, table, count, lod_offset, r, tx, ty);
  float3 val = acc.w > 0.0f ? acc.xyz / acc.w : (float3)(0.0f);
  if (bright_count > 0)
    val += bright_scale * bright_sum_lanes(r, bright_lanes, bright_lane_count, bright_dir, bright_energy, bright_du,
                                           bright_dv, a2);
  dst[(face * n + j) * n + i] = (float4)(val, 0.0f);
}

// base_read: a BaseRead. A lobe narrower than a base texel reads the source's own texels as the constant patches they
// are (the function the reference integrates): the equirect remainder itself, or the base where it is the source's
// cube. A bilinear read, or a cube resampled from an equirect, would be another function of the map, and under such
// a lobe the difference is the whole error. With READ_SOURCE_TEXELS the host then launches specular_fis_pole over the
// texels around the poles, and it rewrites those that are near one (EquirectFrame.near_pole): an early return in
// specular_fis instead measured 1.3 to 1.5 times slower on PoCL.
kernel void specular_fis(global const float4* pyr, global const int* offsets, int levels, global const float4* samples,
                         int count, float lod_offset, global const float4* bright_dir,
                         global const float4* bright_energy, global const float4* bright_du,
                         global const float4* bright_dv, int bright_count, float a2, float bright_scale, int n,
                         int base_read, global const float* src_rem, int sw, int sh, float yaw_cos, float yaw_sin,
                         float reach, global float4* dst) {
  fis_texel(pyr, offsets, levels, samples, count, lod_offset, bright_dir, bright_energy, bright_du, bright_dv,
            bright_count, a2, bright_scale, n, base_read, src_rem, sw, sh, yaw_cos, yaw_sin, reach, dst, 0);
}

kernel void specular_fis_pole(global const float4* pyr, global const int* offsets, int levels,
                              global const float4* samples, int count, float lod_offset,
                              global const float4* bright_dir, global const float4* bright_energy,
                              global const float4* bright_du, global const float4* bright_dv, int bright_count,
                              float a2, float bright_scale, int n, int base_read, global const float* src_rem, int sw,
                              int sh, float yaw_cos, float yaw_sin, float reach, global float4* dst) {
  fis_texel(pyr, offsets, levels, samples, count, lod_offset, bright_dir, bright_energy, bright_du, bright_dv,
            bright_count, a2, bright_scale, n, base_read, src_rem, sw, sh, yaw_cos, yaw_sin, reach, dst, 1);
}

// specular_quadrature's terms, 16 texels at a time in float16 lanes (AVX-512 on PoCL; the scalar loop it replaced was
// not vectorised): the host's table holds the level's texels as 7 planes of `count` floats, count a multiple of 16
// (padding has omega 0): direction x, y, z, exact solid angle omega, and the texel's r, g, b.
kernel void specular_quadrature(global const float* table, int count, global const float4* bright_dir,
                                global const float4* bright_energy, global const float4* bright_du,
                                global const float4* bright_dv, int bright_count, float a2, int n,
                                global const float* bright_lanes, int bright_lane_count, global float4* dst) {
  const int i = get_global_id(0), j = get_global_id(1), face = get_global_id(2);
  if (i >= n || j >= n) return;
  const float3 r = texel_direction(face, i, j, n);
  float16 nr = (float16)(0.0f), ng = (float16)(0.0f), nb = (float16)(0.0f), den = (float16)(0.0f);
  for (int t = 0; t < count; t += 16) {
    const float16 c = r.x * vload16(0, table + t) + r.y * vload16(0, table + count + t) +
                      r.z * vload16(0, table + 2 * count + t);
    const float16 q = 0.5f * (1.0f - c) + 0.5f * a2 * (1.0f + c);
    const float16 w = select((float16)(0.0f), vload16(0, table + 3 * count + t) * c / (q * q), c > 0.0f);
    nr += w * vload16(0, table + 4 * count + t);
    ng += w * vload16(0, table + 5 * count + t);
    nb += w * vload16(0, table + 6 * count + t);
    den += w;
  }
  float3 num = (float3)(lane_sum(nr), lane_sum(ng), lane_sum(nb));
  const float wsum = lane_sum(den);
  if (bright_count > 0)
    num += bright_sum_lanes(r, bright_lanes, bright_lane_count, bright_dir, bright_energy, bright_du, bright_dv, a2);
  const float3 val = wsum > 0.0f ? num / wsum : (float3)(0.0f);
  dst[(face * n + j) * n + i] = (float4)(val, 0.0f);
}

// specular_window: the quadrature over a window of pyramid texels around R, finest next to R and coarser farther out,
// instead of every texel of one level. Ring i reads pyramid level np_i (np_0 the finest, each next one half as fine)
// with weight w(c) (s_{i+1}(c) - s_i(c)), s_i the ramp in c from 0 at cos(beta theta_i) to 1 at cos(theta_i) (s_0 = 0,
// the last ring's outer s = 1): the rings' weights add up to w everywhere, and each ring starts where the lobe has
// fallen off enough for its level's texels to be small next to the distance from R (host/stages/specular_window.h). The sums are
// normalised by the same rings' sum of w, so a constant map stays exactly constant; the bright texels are summed as
// in the other kernels and normalised by the lobe's exact integral (bright_scale), as FIS does.
//
// A work-item is a 4 x 4 block of output texels, one per float16 lane; an 8 x 8 tile (four blocks) shares one list
// of window texels per ring, built on the host: every texel whose centre can carry weight for any of the tile's
// texels. The list is read one texel at a time, the same for every lane, so no lane gathers.
// The GGX weight c / t^2 of the header (without alpha^2 / pi) in lanes, 0 below the horizon.
inline float16 lobe_lanes(float16 c, float a2) {
  const float16 q = 0.5f * (1.0f - c) + 0.5f * a2 * (1.0f + c);
  return select((float16)(0.0f), native_divide(c, q * q), c > 0.0f);
}

kernel void specular_window(global const float* texels, int stride, global const int* entries,
                            global const int* tile_first, global const float4* bands, int rings, float a2,
                            float bright_scale, int n, global const float4* bright_dir,
                            global const float4* bright_energy, int bright_count, global const float* horizon,
                            global float4* dst) {
  const int bx = get_global_id(0), by = get_global_id(1), face = get_global_id(2);
  if (4 * bx >= n || 4 * by >= n) return;
  const float16 li = (float16)(0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3);
  const float16 lj = (float16)(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
  const float16 a = (2.0f * (4 * bx + li + 0.5f)) / n - 1.0f, b = (2.0f * (4 * by + lj + 0.5f)) / n - 1.0f;
  const float3 o = cube_direction(face, 0.0f, 0.0f);
  const float3 u = cube_direction(face, 1.0f, 0.0f) - o, v = cube_direction(face, 0.0f, 1.0f) - o;
  float16 rx = o.x + a * u.x + b * v.x, ry = o.y + a * u.y + b * v.y, rz = o.z + a * u.z + b * v.z;
  const float16 inv = rsqrt(rx * rx + ry * ry + rz * rz);
  rx *= inv;
  ry *= inv;
  rz *= inv;
  const int tiles = n / 8, tile0 = (by / 2) * tiles + bx / 2;
  texels += face * 7 * stride;  // face f's copy of the table: face 0's lists index it
  float16 nr = (float16)(0.0f), ng = (float16)(0.0f), nb = (float16)(0.0f), den = (float16)(0.0f);
  for (int ring = 0; ring < rings; ++ring) {
    const float4 band = bands[ring];  // s_i and s_{i+1} as ramps: clamp(c slope + offset, 0, 1)
    const int e1 = tile_first[tile0 * rings + ring + 1];
    for (int e = tile_first[tile0 * rings + ring]; e < e1; ++e) {
      const int t = entries[e];
      const float16 c = rx * texels[t] + ry * texels[stride + t] + rz * texels[2 * stride + t];
      const float16 part = clamp(c * band.z + band.w, 0.0f, 1.0f) - clamp(c * band.x + band.y, 0.0f, 1.0f);
      const float16 w = texels[3 * stride + t] * part * lobe_lanes(c, a2);
      nr += w * texels[4 * stride + t];
      ng += w * texels[5 * stride + t];
      nb += w * texels[6 * stride + t];
      den += w;
    }
  }
  const float16 norm = select((float16)(0.0f), native_recip(den), den > 0.0f);
  nr *= norm;
  ng *= norm;
  nb *= norm;
  // The bright texels, each a point (the host uses this kernel only where the lobe resolves every bright texel:
  // alpha >= 4 rho, bright_sum's test), those behind every texel of the tile skipped.
  const float3 centre = normalize(cube_direction(face, (16.0f * (bx / 2) + 8.0f) / n - 1.0f, (16.0f * (by / 2) + 8.0f) / n - 1.0f));
  const float behind = horizon[tile0];
  for (int k = 0; k < bright_count; ++k) {
    const float4 l = bright_dir[k];
    if (dot(centre, l.xyz) <= behind) continue;
    const float4 en = bright_energy[k];
    const float16 c = rx * l.x + ry * l.y + rz * l.z;
    const float16 w = bright_scale * lobe_lanes(c, a2);
    nr += w * en.x;
    ng += w * en.y;
    nb += w * en.z;
  }
  float vr[16], vg[16], vb[16];
  vstore16(nr, 0, vr);
  vstore16(ng, 0, vg);
  vstore16(nb, 0, vb);
  for (int k = 0; k < 16; ++k) dst[(face * n + 4 * by + (k >> 2)) * n + 4 * bx + (k & 3)] = (float4)(vr[k], vg[k], vb[k], 0.0f);
}
