// Level 0: the equirect source integrated over each cube texel's footprint (a box filter on the sphere).
//
// The source is piecewise constant over its texels, so a cube texel's value is
//   value(c) = sum_s L_s * area(s inside c) / sum_s area(s inside c)
// over the source texels s. The denominator is the cube texel's solid angle found the same way, so a constant
// map stays exactly constant; the pieces of one source texel over all cube texels add up to its own exact solid
// angle, so energy is kept and a sun smaller than a texel is neither lost nor duplicated.
//
// area(s inside c) is measured in the gnomonic plane of c's face, where c is the axis-aligned rectangle
// [a0, a1] x [b0, b1] and solid angle has density (1 + a^2 + b^2)^(-3/2). A source texel projects to a quad whose
// meridian sides are exactly straight there (great circles) and whose parallel sides are short arcs, taken as
// chords. Clipping the quad by the rectangle is exact; each piece's density is taken at its centroid. The piece's
// share of the quad, times the texel's exact solid angle dphi * (cos theta0 - cos theta1), is its area.
// Neighbouring cube texels clip along the same lines, so a texel is split without gap or overlap.
//
// Each source texel is read as rd x rd cells, so that cells stay short next to the cube texels (upsampling) and
// the chords that stand for arcs of parallels stay short; texels flagged in `fine` (the bright ones, whose
// misplaced area costs most radiance) as rb x rb = (rd q)^2 cells. Only cells inside a cap around the cube
// texel are visited (the cap holds the texel's four corners and so the whole texel, which is geodesically
// convex). Cell edges come from tables built on the host: no transcendental function in the inner loop, and the
// cap's own bounds through kernels/inverse_trig.cl.
//
// keep is the fraction of each source texel kept in the remainder (host/stages/bright_texels.h); the remainder,
// src * keep, is integrated alongside into dst_rem with the same clipped areas.

inline float2 project(float3 d, float3 o, float3 u, float3 v) {
  float t = dot(d, o);
  return (float2)(dot(d, u), dot(d, v)) / t;
}

// Clips the convex polygon p (count vertices) to x >= lo (axis 0) / x <= hi etc.; sign = +1 keeps coord >= edge,
// -1 keeps coord <= edge. Returns the new count.
inline int clip_axis(float2* p, int count, int axis, float edge, float sign) {
  float2 out[10];
  int k = 0;
  for (int i = 0; i < count; ++i) {
    float2 a = p[i], b = p[i + 1 < count ? i + 1 : 0];  // no integer division: it costs more than the clip
    float da = sign * ((axis == 0 ? a.x : a.y) - edge), db = sign * ((axis == 0 ? b.x : b.y) - edge);
    if (da >= 0.0f) out[k++] = a;
    if ((da >= 0.0f) != (db >= 0.0f)) out[k++] = a + (b - a) * (da / (da - db));
  }
  for (int i = 0; i < k; ++i) p[i] = out[i];
  return k;
}

// Solid-angle-weighted area of a polygon in the face plane: its area times the density at its centroid.
// Coordinates are taken relative to the first vertex: cells can be 1e-4 across at coordinates near 1, where
// absolute cross products would cancel away most of a float's digits.
inline float weighted_area(const float2* p, int count) {
  const float2 o = p[0];
  float a = 0.0f, cx = 0.0f, cy = 0.0f;
  for (int i = 1; i + 1 < count; ++i) {
    float2 q = p[i] - o, r = p[i + 1] - o;
    float c = q.x * r.y - r.x * q.y;
    a += c;
    cx += (q.x + r.x) * c;
    cy += (q.y + r.y) * c;
  }
  if (fabs(a) < 1e-30f) return 0.0f;
  cx = o.x + cx / (3.0f * a);
  cy = o.y + cy / (3.0f * a);
  float r2 = 1.0f + cx * cx + cy * cy;
  return 0.5f * fabs(a) * rsqrt(r2) / r2;
}

// x / |x| through rsqrt: the cap's bounds need no more (PoCL's normalize guards against overflow at a cost).
inline float3 unit(float3 x) { return x * rsqrt(dot(x, x)); }

kernel void resample_footprint(global const float* src, global const float* keep, global const uchar* fine, int w, int h, int rd, int q,
                               global const float* col_cos, global const float* col_sin, global const float* row_cos,
                               global const float* row_sin, global const float* row_omega_fine,
                               global const float* row_omega_dim, float yaw_cos, float yaw_sin, int n,
                               global float4* dst, global float4* dst_rem) {
  int i = get_global_id(0), j = get_global_id(1), face = get_global_id(2);
  if (i >= n || j >= n) return;
  const float a0 = 2.0f * i / n - 1.0f, a1 = 2.0f * (i + 1) / n - 1.0f;
  const float b0 = 2.0f * j / n - 1.0f, b1 = 2.0f * (j + 1) / n - 1.0f;
  // The face basis d = o + a u + b v, turned into the source's frame (the texel sees the source at R^-1 d).
  float3 o = cube_direction(face, 0.0f, 0.0f);
  float3 u = cube_direction(face, 1.0f, 0.0f) - o, v = cube_direction(face, 0.0f, 1.0f) - o;
#define UNYAW(q) (float3)(yaw_cos * (q).x - yaw_sin * (q).z, (q).y, yaw_sin * (q).x + yaw_cos * (q).z)
  o = UNYAW(o);
  u = UNYAW(u);
  v = UNYAW(v);
  // The cap around the texel, in source texels.
  const float3 dc = unit(o + 0.5f * (a0 + a1) * u + 0.5f * (b0 + b1) * v);
  // The cap's radius from the longest chord to a corner, rho = 2 asin(chord / 2): well conditioned, where acos of a
  // cosine near 1 is not.
  float chord2 = 0.0f;
  const float2 corner_ab[4] = {(float2)(a0, b0), (float2)(a1, b0), (float2)(a0, b1), (float2)(a1, b1)};
  for (int k = 0; k < 4; ++k) {
    const float3 dk = unit(o + corner_ab[k].x * u + corner_ab[k].y * v) - dc;
    chord2 = fmax(chord2, dot(dk, dk));
  }
  const int rb = rd * q, gw = w * rb, gh = h * rb;
  const float rho0 = 2.0f * fast_asin(fmin(0.5f * sqrt(chord2), 1.0f)) * 1.001f + 1e-5f;
  // The cap's centre; phi_c is within phi_error of atan2 (kernels/inverse_trig.cl: 2e-6 rad and rounding), theta_c
  // within 4e-7 of acos: both inside the margins below.
  const float theta_c = fast_acos(clamp(dc.y, -1.0f, 1.0f)), phi_c = fast_atan2(dc.z, dc.x);
  const float st = sqrt(dc.x * dc.x + dc.z * dc.z), phi_error = 4e-6f;
  // The texels (and, in cell units, the cells) that can touch the cap: rows [jlo, jhi], unwrapped columns
  // [klo, khi]; all columns when the cap holds a pole.
  int jlo, jhi, klo, khi, fjlo, fjhi, fklo = 0, fkhi = gw - 1;
  bool all_columns = true;
  {
    // Margins: a texel's polygon takes its parallels as chords, whose great circles bulge poleward by at most
    // (dphi^2 / 16) (dphi = 2 pi / w, or a cell's width), so rows reach that far past their nominal edges; its
    // meridian sides are exact. The cap's bounds need no more than that, and 1e-5 for rounding.
    const float dphi_t = 2.0f * PI_F / w, sag = dphi_t * dphi_t / 16.0f + 1e-5f;
    const float rho = rho0 + sag;
    jlo = clamp((int)floor((theta_c - rho) / PI_F * h), 0, h - 1);
    jhi = clamp((int)floor((theta_c + rho) / PI_F * h), 0, h - 1);
    klo = 0;
    khi = w - 1;
    const float sr = sin_upper(rho);
    if (theta_c - rho > 0.0f && theta_c + rho < PI_F && sr < st) {
      const float dphi = fast_asin(sr / st) + 1e-5f + phi_error;
      klo = (int)floor((phi_c - dphi + PI_F) / (2.0f * PI_F) * w);
      khi = (int)floor((phi_c + dphi + PI_F) / (2.0f * PI_F) * w);
      if (khi - klo >= w) {
        klo = 0;
        khi = w - 1;
      }
    }
    const float rf = rho0 + PI_F / gh;
    fjlo = (int)floor((theta_c - rf) / PI_F * gh);
    fjhi = (int)floor((theta_c + rf) / PI_F * gh);
    const float sf = sin_upper(rf);
    if (theta_c - rf > 0.0f && theta_c + rf < PI_F && sf < st && khi - klo < w - 1) {
      const float dphi = fast_asin(sf / st) + 2.0f * PI_F / gw + phi_error;
      fklo = (int)floor((phi_c - dphi + PI_F) / (2.0f * PI_F) * gw);
      fkhi = (int)floor((phi_c + dphi + PI_F) / (2.0f * PI_F) * gw);
      all_columns = fkhi - fklo >= gw;
    }
  }
  float4 e = (float4)(0.0f), e_comp = (float4)(0.0f), r = (float4)(0.0f), r_comp = (float4)(0.0f);
  float area = 0.0f, area_comp = 0.0f;
  for (int sj = jlo; sj <= jhi; ++sj) {
    for (int kk = klo; kk <= khi; ++kk) {
      const int si = kk < 0 ? kk + w : (kk >= w ? kk - w : kk);  // klo > -w and khi < 2 w
      const float4 s = (float4)(vload3(sj * w + si, src), keep[sj * w + si]);
      // A bright texel is cut into rb x rb cells, any other into rd x rd: the edge tables are at rb per texel.
      const bool fine_texel = fine[sj * w + si] != 0;
      const int cells = fine_texel ? rb : rd, step = fine_texel ? 1 : q;
      for (int cy = 0; cy < cells; ++cy) {
        const int fj = sj * rb + cy * step;
        if (fj + step <= fjlo || fj > fjhi) continue;
        const float z0 = row_cos[fj], z1 = row_cos[fj + step], s0 = row_sin[fj], s1 = row_sin[fj + step];
        // The cell's exact solid angle, tabulated in double: z0 - z1 in float loses its digits near the poles.
        const float omega = fine_texel ? row_omega_fine[fj] : row_omega_dim[sj * rd + cy];
        for (int cx = 0; cx < cells; ++cx) {
          const int fk = kk * rb + cx * step;  // unwrapped, like [fklo, fkhi]
          if (!all_columns && (fk + step <= fklo || fk > fkhi)) continue;
          const int fi = si * rb + cx * step;
          const float cp0 = col_cos[fi], sp0 = col_sin[fi], cp1 = col_cos[fi + step], sp1 = col_sin[fi + step];
          const float3 d[4] = {(float3)(s0 * cp0, z0, s0 * sp0), (float3)(s0 * cp1, z0, s0 * sp1),
                               (float3)(s1 * cp1, z1, s1 * sp1), (float3)(s1 * cp0, z1, s1 * sp0)};
          float2 poly[10];
          bool behind = false;
          float2 lo = (float2)(INFINITY), hi = (float2)(-INFINITY);
          for (int qq = 0; qq < 4; ++qq) {
            if (dot(d[qq], o) <= 1e-3f) behind = true;
            poly[qq] = project(d[qq], o, u, v);
            lo = fmin(lo, poly[qq]);
            hi = fmax(hi, poly[qq]);
          }
          if (behind) continue;  // a cell leaving the face's hemisphere lies on another face
          if (hi.x <= a0 || lo.x >= a1 || hi.y <= b0 || lo.y >= b1) continue;
          float frac = 1.0f;
          if (lo.x < a0 || hi.x > a1 || lo.y < b0 || hi.y > b1) {
            const float full = weighted_area(poly, 4);
            // Only the sides the quad crosses: clipping by a side it lies within returns it unchanged.
            int count = 4;
            if (lo.x < a0) count = clip_axis(poly, count, 0, a0, 1.0f);
            if (hi.x > a1) count = clip_axis(poly, count, 0, a1, -1.0f);
            if (lo.y < b0) count = clip_axis(poly, count, 1, b0, 1.0f);
            if (hi.y > b1) count = clip_axis(poly, count, 1, b1, -1.0f);
            frac = (count >= 3 && full > 0.0f) ? weighted_area(poly, count) / full : 0.0f;
            if (frac <= 0.0f) continue;
          }
          const float a = frac * omega;
          // Compensated sums: a cube texel may cover hundreds of thousands of cells at small face sizes.
          const float4 term = s * a - e_comp;
          const float4 t = e + term;
          e_comp = (t - e) - term;
          e = t;
          const float4 rterm = s * (s.w * a) - r_comp;
          const float4 rt = r + rterm;
          r_comp = (rt - r) - rterm;
          r = rt;
          const float at = a - area_comp;
          const float tt = area + at;
          area_comp = (tt - area) - at;
          area = tt;
        }
      }
    }
  }
  float4 val = area > 0.0f ? e / area : (float4)(0.0f);
  val.w = area;  // the texel's solid angle as measured here (read by the tests)
  dst[(face * n + j) * n + i] = val;
  float4 rem = area > 0.0f ? r / area : (float4)(0.0f);
  rem.w = area;
  dst_rem[(face * n + j) * n + i] = rem;
}
