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
// Where the source is turned by a whole number of columns, w % 4 == 0 and h and n are even, resample_footprint_symmetric does the same work
// once for every 16 texels (host/stages/resample.cpp picks it). The equirect grid is unchanged by a quarter turn
// about +Y (a shift of w / 4 columns), by the mirror phi -> -phi (column i -> w - 1 - i) and by the mirror y -> -y
// (row j -> h - 1 - j), and so is the cube's texel grid: the side faces +X, +Z, -X, -Z are quarter turns of +X, each
// of them mirrored in a or in b is itself, +Y is four quarter turns of one of its quadrants and -Y is +Y mirrored in
// y. A texel's clipped cell areas are therefore those of each of its images under these maps, the image reading the
// source texel the map takes its own to: one work-item clips the cells of one texel of a quadrant of +X (16 images)
// or of +Y (8 images) and adds every area to all the images at once, as float16 lanes.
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

// The texels (and, in cell units, the cells) that can touch the cap around a cube texel: rows [jlo, jhi], unwrapped
// columns [klo, khi]; all columns when the cap holds a pole.
typedef struct {
  int jlo, jhi, klo, khi, fjlo, fjhi, fklo, fkhi;
  bool all_columns;
} CapBounds;

// The cap around the texel [a0, a1] x [b0, b1] of the face with basis o, u, v, in a w x h source read as rb cells
// per texel.
inline CapBounds cap_bounds(float3 o, float3 u, float3 v, float a0, float a1, float b0, float b1, int w, int h,
                            int rb) {
  const float3 dc = unit(o + 0.5f * (a0 + a1) * u + 0.5f * (b0 + b1) * v);
  // The cap's radius from the longest chord to a corner, rho = 2 asin(chord / 2): well conditioned, where acos of a
  // cosine near 1 is not.
  float chord2 = 0.0f;
  const float2 corner_ab[4] = {(float2)(a0, b0), (float2)(a1, b0), (float2)(a0, b1), (float2)(a1, b1)};
  for (int k = 0; k < 4; ++k) {
    const float3 dk = unit(o + corner_ab[k].x * u + corner_ab[k].y * v) - dc;
    chord2 = fmax(chord2, dot(dk, dk));
  }
  const int gw = w * rb, gh = h * rb;
  const float rho0 = 2.0f * fast_asin(fmin(0.5f * sqrt(chord2), 1.0f)) * 1.001f + 1e-5f;
  // The cap's centre; phi_c is within phi_error of atan2 (kernels/inverse_trig.cl: 2e-6 rad and rounding), theta_c
  // within 4e-7 of acos: both inside the margins below.
  const float theta_c = fast_acos(clamp(dc.y, -1.0f, 1.0f)), phi_c = fast_atan2(dc.z, dc.x);
  const float st = sqrt(dc.x * dc.x + dc.z * dc.z), phi_error = 4e-6f;
  CapBounds c;
  c.fklo = 0, c.fkhi = gw - 1, c.all_columns = true;
  // Margins: a texel's polygon takes its parallels as chords, whose great circles bulge poleward by at most
  // (dphi^2 / 16) (dphi = 2 pi / w, or a cell's width), so rows reach that far past their nominal edges; its
  // meridian sides are exact. The cap's bounds need no more than that, and 1e-5 for rounding.
  const float dphi_t = 2.0f * PI_F / w, sag = dphi_t * dphi_t / 16.0f + 1e-5f;
  const float rho = rho0 + sag;
  c.jlo = clamp((int)floor((theta_c - rho) / PI_F * h), 0, h - 1);
  c.jhi = clamp((int)floor((theta_c + rho) / PI_F * h), 0, h - 1);
  c.klo = 0;
  c.khi = w - 1;
  const float sr = sin_upper(rho);
  if (theta_c - rho > 0.0f && theta_c + rho < PI_F && sr < st) {
    const float dphi = fast_asin(sr / st) + 1e-5f + phi_error;
    c.klo = (int)floor((phi_c - dphi + PI_F) / (2.0f * PI_F) * w);
    c.khi = (int)floor((phi_c + dphi + PI_F) / (2.0f * PI_F) * w);
    if (c.khi - c.klo >= w) {
      c.klo = 0;
      c.khi = w - 1;
    }
  }
  const float rf = rho0 + PI_F / gh;
  c.fjlo = (int)floor((theta_c - rf) / PI_F * gh);
  c.fjhi = (int)floor((theta_c + rf) / PI_F * gh);
  const float sf = sin_upper(rf);
  if (theta_c - rf > 0.0f && theta_c + rf < PI_F && sf < st && c.khi - c.klo < w - 1) {
    const float dphi = fast_asin(sf / st) + 2.0f * PI_F / gw + phi_error;
    c.fklo = (int)floor((phi_c - dphi + PI_F) / (2.0f * PI_F) * gw);
    c.fkhi = (int)floor((phi_c + dphi + PI_F) / (2.0f * PI_F) * gw);
    c.all_columns = c.fkhi - c.fklo >= gw;
  }
  return c;
}

// The cell with corners d[0..3] (unit directions in the source's frame) clipped to the texel [a0, a1] x [b0, b1]:
// its solid angle there, omega times the clipped share of its weighted area; 0 where it misses the texel.
inline float cell_area_in_texel(const float3* d, float3 o, float3 u, float3 v, float a0, float a1, float b0,
                                float b1, float omega) {
  float2 poly[10];
  float2 lo = (float2)(INFINITY), hi = (float2)(-INFINITY);
  for (int qq = 0; qq < 4; ++qq) {
    if (dot(d[qq], o) <= 1e-3f) return 0.0f;  // a cell leaving the face's hemisphere lies on another face
    poly[qq] = project(d[qq], o, u, v);
    lo = fmin(lo, poly[qq]);
    hi = fmax(hi, poly[qq]);
  }
  if (hi.x <= a0 || lo.x >= a1 || hi.y <= b0 || lo.y >= b1) return 0.0f;
  if (!(lo.x < a0 || hi.x > a1 || lo.y < b0 || hi.y > b1)) return omega;
  const float full = weighted_area(poly, 4);
  // Only the sides the quad crosses: clipping by a side it lies within returns it unchanged.
  int count = 4;
  if (lo.x < a0) count = clip_axis(poly, count, 0, a0, 1.0f);
  if (hi.x > a1) count = clip_axis(poly, count, 0, a1, -1.0f);
  if (lo.y < b0) count = clip_axis(poly, count, 1, b0, 1.0f);
  if (hi.y > b1) count = clip_axis(poly, count, 1, b1, -1.0f);
  const float frac = (count >= 3 && full > 0.0f) ? weighted_area(poly, count) / full : 0.0f;
  return frac > 0.0f ? frac * omega : 0.0f;
}

// The four corners of the cell with edges at table rows fj, fj + step and columns fi, fi + step.
inline void cell_corners(global const float* col_cos, global const float* col_sin, global const float* row_cos,
                         global const float* row_sin, int fj, int fi, int step, float3* d) {
  const float z0 = row_cos[fj], z1 = row_cos[fj + step], s0 = row_sin[fj], s1 = row_sin[fj + step];
  const float cp0 = col_cos[fi], sp0 = col_sin[fi], cp1 = col_cos[fi + step], sp1 = col_sin[fi + step];
  d[0] = (float3)(s0 * cp0, z0, s0 * sp0);
  d[1] = (float3)(s0 * cp1, z0, s0 * sp1);
  d[2] = (float3)(s1 * cp1, z1, s1 * sp1);
  d[3] = (float3)(s1 * cp0, z1, s1 * sp0);
}

// The face basis d = o + a u + b v, turned into the source's frame (the texel sees the source at R^-1 d).
inline void face_basis(int face, float yaw_cos, float yaw_sin, float3* o, float3* u, float3* v) {
#define UNYAW(q) (float3)(yaw_cos * (q).x - yaw_sin * (q).z, (q).y, yaw_sin * (q).x + yaw_cos * (q).z)
  const float3 c = cube_direction(face, 0.0f, 0.0f);
  *o = UNYAW(c);
  *u = UNYAW(cube_direction(face, 1.0f, 0.0f) - c);
  *v = UNYAW(cube_direction(face, 0.0f, 1.0f) - c);
#undef UNYAW
}

// Compensated sums: a cube texel may cover hundreds of thousands of cells at small face sizes.
#define KAHAN_ADD(sum, comp, x)               \
  do {                                        \
    const __typeof__(sum) term_ = (x) - (comp); \
    const __typeof__(sum) t_ = (sum) + term_; \
    (comp) = (t_ - (sum)) - term_;            \
    (sum) = t_;                               \
  } while (0)

kernel void resample_footprint(global const float* src, global const float* keep, global const uchar* fine, int w, int h, int rd, int q,
                               global const float* col_cos, global const float* col_sin, global const float* row_cos,
                               global const float* row_sin, global const float* row_omega_fine,
                               global const float* row_omega_dim, float yaw_cos, float yaw_sin, int n,
                               global float4* dst, global float4* dst_rem) {
  int i = get_global_id(0), j = get_global_id(1), face = get_global_id(2);
  if (i >= n || j >= n) return;
  const float a0 = 2.0f * i / n - 1.0f, a1 = 2.0f * (i + 1) / n - 1.0f;
  const float b0 = 2.0f * j / n - 1.0f, b1 = 2.0f * (j + 1) / n - 1.0f;
  float3 o, u, v;
  face_basis(face, yaw_cos, yaw_sin, &o, &u, &v);
  const int rb = rd * q;
  const CapBounds c = cap_bounds(o, u, v, a0, a1, b0, b1, w, h, rb);
  float4 e = (float4)(0.0f), e_comp = (float4)(0.0f), r = (float4)(0.0f), r_comp = (float4)(0.0f);
  float area = 0.0f, area_comp = 0.0f;
  for (int sj = c.jlo; sj <= c.jhi; ++sj) {
    for (int kk = c.klo; kk <= c.khi; ++kk) {
      const int si = kk < 0 ? kk + w : (kk >= w ? kk - w : kk);  // klo > -w and khi < 2 w
      const float4 s = (float4)(vload3(sj * w + si, src), keep[sj * w + si]);
      // A bright texel is cut into rb x rb cells, any other into rd x rd: the edge tables are at rb per texel.
      const bool fine_texel = fine[sj * w + si] != 0;
      const int cells = fine_texel ? rb : rd, step = fine_texel ? 1 : q;
      for (int cy = 0; cy < cells; ++cy) {
        const int fj = sj * rb + cy * step;
        if (fj + step <= c.fjlo || fj > c.fjhi) continue;
        // The cell's exact solid angle, tabulated in double: z0 - z1 in float loses its digits near the poles.
        const float omega = fine_texel ? row_omega_fine[fj] : row_omega_dim[sj * rd + cy];
        for (int cx = 0; cx < cells; ++cx) {
          const int fk = kk * rb + cx * step;  // unwrapped, like [fklo, fkhi]
          if (!c.all_columns && (fk + step <= c.fklo || fk > c.fkhi)) continue;
          float3 d[4];
          cell_corners(col_cos, col_sin, row_cos, row_sin, fj, si * rb + cx * step, step, d);
          const float a = cell_area_in_texel(d, o, u, v, a0, a1, b0, b1, omega);
          if (a <= 0.0f) continue;
          KAHAN_ADD(e, e_comp, s * a);
          KAHAN_ADD(r, r_comp, s * (s.w * a));
          KAHAN_ADD(area, area_comp, a);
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

// Image m of the base texel (i, j) (see the top of the file): its face and texel, and how it reads the source:
// column si -> (mirror_col ? w - 1 - si : si) + shift (mod w), row sj -> mirror_row ? h - 1 - sj : sj.
// Side (kind 0, base on +X): m = 4 k + 2 mb + ma, quarter turn k (+X, +Z, -X, -Z), mirrored in a when ma, in b when
// mb. Polar (kind 1, base on +Y): m = 2 k + f, quarter turn k of +Y, and on -Y when f; m >= 8 are not images.
typedef struct {
  int face, ti, tj, shift;
  bool mirror_col, mirror_row;
} Image;

inline Image image_of(int kind, int m, int i, int j, int n, int w) {
  Image im;
  im.shift = (kind == 0 ? m >> 2 : (m >> 1) & 3) * (w / 4);
  if (kind == 0) {
    const int k = m >> 2;
    const bool ma = m & 1, mb = m & 2;
    im.face = k == 0 ? 0 : k == 1 ? 4 : k == 2 ? 1 : 5;
    im.ti = ma ? n - 1 - i : i;
    im.tj = mb ? n - 1 - j : j;
    im.mirror_col = ma;
    im.mirror_row = mb;
  } else {
    // A quarter turn about +Y takes +Y's texel (ti, tj) to (n - 1 - tj, ti); -Y's texel (ti, tj) is +Y's
    // (ti, n - 1 - tj) mirrored in y.
    int ti = i, tj = j;
    for (int r = 0; r < ((m >> 1) & 3); ++r) {
      const int t = ti;
      ti = n - 1 - tj;
      tj = t;
    }
    const bool f = m & 1;
    im.face = f ? 3 : 2;
    im.ti = ti;
    im.tj = f ? n - 1 - tj : tj;
    im.mirror_col = false;
    im.mirror_row = f;
  }
  return im;
}

// The source texel (sj, si) of the base as each image reads it: its index in every lane.
inline int16 image_texels(int16 mirror_col, int16 mirror_row, int16 shift, int sj, int si, int w, int h) {
  int16 col = select((int16)(si), (int16)(w - 1 - si), mirror_col) + shift;
  col = select(col, col - w, col >= (int16)(w));
  const int16 row = select((int16)(sj), (int16)(h - 1 - sj), mirror_row);
  return row * w + col;
}

// Per lane: the image's radiance (R, G, B), its remainder's (R, G, B: radiance times keep), and each one's
// compensation; and the measured solid angle.
typedef struct {
  float16 e[3], e_comp[3], r[3], r_comp[3], area, area_comp;
} LaneSums;

kernel void resample_footprint_symmetric(global const float* src, global const float* keep,
                                         global const uint* fine_orbit, int w, int h, int rd, int q,
                                         global const float* col_cos, global const float* col_sin,
                                         global const float* row_cos, global const float* row_sin,
                                         global const float* row_omega_fine, global const float* row_omega_dim,
                                         int yaw_cols, int n, global float4* dst, global float4* dst_rem) {
  const int i = get_global_id(0), j = get_global_id(1), kind = get_global_id(2);
  if (i >= n / 2 || j >= n / 2) return;
  const float a0 = 2.0f * i / n - 1.0f, a1 = 2.0f * (i + 1) / n - 1.0f;
  const float b0 = 2.0f * j / n - 1.0f, b1 = 2.0f * (j + 1) / n - 1.0f;
  float3 o, u, v;
  face_basis(kind == 0 ? 0 : 2, 1.0f, 0.0f, &o, &u, &v);
  const int rb = rd * q;
  const CapBounds c = cap_bounds(o, u, v, a0, a1, b0, b1, w, h, rb);
  // The images' maps, a lane each; lanes past the images (8 to 15 for polar) read lane 0's texels with no weight.
  // A source turned by whole columns is read yaw_cols columns on: the world's column c is the file's c + yaw_cols.
  const int images = kind == 0 ? 16 : 8;
  int mc[16], mr[16], sh[16];
  for (int m = 0; m < 16; ++m) {
    const Image im = image_of(kind, m < images ? m : 0, i, j, n, w);
    mc[m] = im.mirror_col ? -1 : 0, mr[m] = im.mirror_row ? -1 : 0, sh[m] = (im.shift + yaw_cols) % w;
  }
  const int16 mirror_col = vload16(0, mc), mirror_row = vload16(0, mr), shift = vload16(0, sh);
  const uint valid = kind == 0 ? 0xffffu : 0xffu;
  const int orbit_shift = kind == 0 ? 0 : 16;  // fine_orbit: side images' bits 0-15, polar images' bits 16-23
  LaneSums sum;
  for (int k = 0; k < 3; ++k) sum.e[k] = sum.e_comp[k] = sum.r[k] = sum.r_comp[k] = (float16)(0.0f);
  sum.area = sum.area_comp = (float16)(0.0f);
  for (int sj = c.jlo; sj <= c.jhi; ++sj) {
    for (int kk = c.klo; kk <= c.khi; ++kk) {
      const int si = kk < 0 ? kk + w : (kk >= w ? kk - w : kk);  // klo > -w and khi < 2 w
      // Which images read a bright texel here (cut into rb x rb cells) and which a dim one (rd x rd).
      const uint fine_lanes = (fine_orbit[sj * w + si] >> orbit_shift) & valid, dim_lanes = valid & ~fine_lanes;
      float16 rgb[3], rem[3];
      bool loaded = false;
      for (int pass = 0; pass < 2; ++pass) {
        const uint lanes = pass == 0 ? dim_lanes : fine_lanes;
        if (lanes == 0) continue;
        const bool fine_pass = pass == 1;
        const int cells = fine_pass ? rb : rd, step = fine_pass ? 1 : q;
        float lane_w[16];
        for (int m = 0; m < 16; ++m) lane_w[m] = (lanes >> m) & 1 ? 1.0f : 0.0f;
        const float16 weight = vload16(0, lane_w);
        for (int cy = 0; cy < cells; ++cy) {
          const int fj = sj * rb + cy * step;
          if (fj + step <= c.fjlo || fj > c.fjhi) continue;
          const float omega = fine_pass ? row_omega_fine[fj] : row_omega_dim[sj * rd + cy];
          for (int cx = 0; cx < cells; ++cx) {
            const int fk = kk * rb + cx * step;
            if (!c.all_columns && (fk + step <= c.fklo || fk > c.fkhi)) continue;
            float3 d[4];
            cell_corners(col_cos, col_sin, row_cos, row_sin, fj, si * rb + cx * step, step, d);
            const float a = cell_area_in_texel(d, o, u, v, a0, a1, b0, b1, omega);
            if (a <= 0.0f) continue;
            if (!loaded) {
              // The images' source texels, read once for all their cells.
              int at[16];
              vstore16(image_texels(mirror_col, mirror_row, shift, sj, si, w, h), 0, at);
              float lr[16], lg[16], lb[16], lk[16];
              for (int m = 0; m < 16; ++m) {
                lr[m] = src[3 * at[m]], lg[m] = src[3 * at[m] + 1], lb[m] = src[3 * at[m] + 2];
                lk[m] = keep[at[m]];
              }
              rgb[0] = vload16(0, lr), rgb[1] = vload16(0, lg), rgb[2] = vload16(0, lb);
              const float16 kept = vload16(0, lk);
              for (int ch = 0; ch < 3; ++ch) rem[ch] = rgb[ch] * kept;
              loaded = true;
            }
            const float16 wa = weight * a;
            for (int ch = 0; ch < 3; ++ch) {
              KAHAN_ADD(sum.e[ch], sum.e_comp[ch], rgb[ch] * wa);
              KAHAN_ADD(sum.r[ch], sum.r_comp[ch], rem[ch] * wa);
            }
            KAHAN_ADD(sum.area, sum.area_comp, wa);
          }
        }
      }
    }
  }
  float er[3][16], rr[3][16], ar[16];
  for (int ch = 0; ch < 3; ++ch) vstore16(sum.e[ch], 0, er[ch]), vstore16(sum.r[ch], 0, rr[ch]);
  vstore16(sum.area, 0, ar);
  for (int m = 0; m < images; ++m) {
    const Image im = image_of(kind, m, i, j, n, w);
    const float area = ar[m], inv = area > 0.0f ? 1.0f / area : 0.0f;
    const int at = (im.face * n + im.tj) * n + im.ti;
    dst[at] = (float4)(er[0][m] * inv, er[1][m] * inv, er[2][m] * inv, area);
    dst_rem[at] = (float4)(rr[0][m] * inv, rr[1][m] * inv, rr[2][m] * inv, area);
  }
}
