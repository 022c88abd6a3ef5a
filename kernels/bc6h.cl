// BC6H_UF16 encoding, one work item per 4x4 block (Khronos Data Format Specification 1.3, "BPTC Compressed Texture
// Image Formats", BC6H; host/io/bc6h_decoder.h restates the decoding this inverts).
//
// The decoder interpolates the endpoints' 16-bit unquantised values u linearly and finishes h = (u * 31) >> 6, the
// bits of a half float: so the fit works in that domain. A texel's value v in [0, 65504] maps to the continuous
// half-bit value hb(v) (v * 2^24 below 2^-14, else (bits(v) - (112 << 23)) / 2^13: piecewise linear in log2 v) and
// to the target t = (hb + 0.5) * 64 / 31, the u that finishes to it on average.
// Per region (all 16 texels, or each half of one of the 32 partitions):
//   - weights W_i = (m_i + 0.03 max m)^2, m_i the texel's largest channel: the squared linear error is about
//     W (dt)^2, so a weighted least-squares fit in t follows the linear error (which the luminance relRMSE and the
//     block means judge) while a dim texel beside a sun keeps a say in its colour;
//   - endpoints: the weighted mean plus and minus the extent along the principal axis of the t's (power iteration),
//     oriented so the anchor texel sits nearer the first endpoint (its index loses its top bit), then refitted twice
//     by weighted least squares given each texel's interpolation weight (not at all when ranking partitions).
// Every candidate mode quantises those endpoints (deltas clamped to their range), decodes its palette exactly as a
// decoder does and picks each texel's index by the smallest error E = (dY)^2 + wc |dRGB|^2 (linear; dY the
// luminance error). wc = 0.03 min((max m / (m_i + f max m))^2, 10^4), with f = 5 min m / max m clamped to [0.005,
// 0.05]: 0.05 in a block that spans up to a factor 100, falling to 0.005 at a factor 1000 (a sun and its sky). So a
// dim texel beside a bright one weighs its RGB error up to 400 (beside a sun 10^4) times more, and its colour holds
// without giving up the bright texels' luminance. (f used to step from 0.05 to 0.005 at a factor 1000, which turned
// a light's rim purple in a block spanning 999.) The index searched is the one nearest the texel's least-squares
// place along the line (that E, linearised in the unquantised domain) and its neighbours, one either side (two in a
// block that spans more than a factor 16). The
// block's score is the sum of E plus 4 (dS)^2, dS the amount by which the decoded block's sum of Y misses the
// float block's by more than 2%: so the block's mean (its light) holds. The best of the one-region modes (11..14)
// is refined by a descent on its quantised endpoints (bc6h_refine) unless it is within 0.2% rms; where it is above
// 2% rms, or the block spans more than a factor 16, the two-region modes 1..10 are tried on the partitions whose
// unquantised fits leave the least weighted residual (the best 4 in a block that spans more than a factor 16, else
// 2; all 32 measured no better); the best of them refined too, and the block keeps the lower score. Last,
// bc6h_balance moves single indices by one step while the block's mean is off by more than 2%.
// For speed, the fits and scores work on all 16 texels at once: a vector per channel whose lanes are the texels
// (float16, run as SIMD instructions on a CPU), the palette entry a texel picks computed in its lane from
// its region's endpoints, as a decoder does, instead of read from a table. Texels outside a region weigh 0 in its
// fit. The descent unquantises only the endpoint channel a move changes.
// Values outside [0, 65504] are clamped (negatives to 0); each clamped channel value is counted.

// The score's weights (E above): luminance, RGB, the RGB term's floor (its largest and smallest, and the span at
// which it starts to fall: BC6H_FALL) and cap (wc); the squared error (relative to the block's sum of E at zero) past
// which two regions are tried, and under which the one-region descent is skipped; the block mean's tolerance and
// weight; the partitions tried in a block spanning more than a factor 16.
#define BC6H_LUMA 1.0f
#define BC6H_CHROMA 0.03f
#define BC6H_REL 0.05f
#define BC6H_REL_SUN 0.005f
#define BC6H_FALL 100.0f
#define BC6H_RELMAX 1e4f
#define BC6H_TWO_T 4e-4f
#define BC6H_GOOD 4e-6f
#define BC6H_MEAN 0.02f
#define BC6H_MEANW 4.0f
#define BC6H_FAR_SHAPES 4
constant float kBc6hLuma[3] = {0.2126f, 0.7152f, 0.0722f};
// The interpolation weights (of 64) of the specification's 3- and 4-bit indices: round(64 k / (steps - 1)), as
// bc6h_lane_weight computes them per lane.
constant int kBc6hW3[8] = {0, 9, 18, 27, 37, 46, 55, 64};
constant int kBc6hW4[16] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};
// Each lane's texel (vectors whose lanes are a block's 16 texels).
#define BC6H_LANE ((int16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
// Per mode (the specification's 1..14): code, regions, transformed, endpoint bits, delta bits R, G, B.
constant int kBc6hModes[14][7] = {
    {0x00, 2, 1, 10, 5, 5, 5}, {0x01, 2, 1, 7, 6, 6, 6},  {0x02, 2, 1, 11, 5, 4, 4},  {0x06, 2, 1, 11, 4, 5, 4},
    {0x0a, 2, 1, 11, 4, 4, 5}, {0x0e, 2, 1, 9, 5, 5, 5},  {0x12, 2, 1, 8, 6, 5, 5},   {0x16, 2, 1, 8, 5, 6, 5},
    {0x1a, 2, 1, 8, 5, 5, 6},  {0x1e, 2, 0, 6, 6, 6, 6},  {0x03, 1, 0, 10, 10, 10, 10}, {0x07, 1, 1, 11, 9, 9, 9},
    {0x0b, 1, 1, 12, 8, 8, 8}, {0x0f, 1, 1, 16, 4, 4, 4}};

inline float bc6h_half_bits(float v) {
  return v < 6.103515625e-05f ? v * 16777216.0f : (float)(as_uint(v) - (112u << 23)) * (1.0f / 8192.0f);
}

inline float bc6h_half_to_float(int h) {
  return h < 0x400 ? (float)h * 5.9604644775390625e-08f : as_float((uint)(h + (112 << 10)) << 13);
}

inline int bc6h_unquantize(int q, int bits) {
  if (bits >= 15 || q == 0) return q;
  if (q == (1 << bits) - 1) return 0xFFFF;
  return ((q << 16) + 0x8000) >> bits;
}

// The q of `bits` whose unquantised value is nearest u.
inline int bc6h_quantize(float u, int bits) {
  const int top = (1 << bits) - 1;
  const int q0 = clamp((int)(u * (float)(1 << bits) * (1.0f / 65536.0f)), 0, top);
  int best = q0;
  float bestErr = fabs((float)bc6h_unquantize(q0, bits) - u);
  for (int q = max(q0 - 1, 0); q <= min(q0 + 1, top); ++q) {
    const float e = fabs((float)bc6h_unquantize(q, bits) - u);
    if (e < bestErr) { bestErr = e; best = q; }
  }
  return best;
}

typedef struct {
  float v[16][3];  // the clamped linear values
  float wc[16];    // the weight of a texel's RGB error beside its luminance error
  // v and wc again, the targets in the unquantised domain (lt) and the least-squares weights (lw): vectors whose
  // lanes are the texels
  float16 lv[3], lt[3], lw, lwc;
  int far;         // the block spans more than a factor 16
  float ysum;      // the block's sum of luminance
} Bc6hTexels;

// The sum of x's 16 lanes.
inline float bc6h_lane_sum(float16 x) {
  const float8 a = x.lo + x.hi;
  const float4 b = a.lo + a.hi;
  const float2 c = b.lo + b.hi;
  return c.x + c.y;
}

// The smallest and the largest of x's 16 lanes.
inline float bc6h_lane_min(float16 x) {
  const float8 a = fmin(x.lo, x.hi);
  const float4 b = fmin(a.lo, a.hi);
  const float2 c = fmin(b.lo, b.hi);
  return fmin(c.x, c.y);
}
inline float bc6h_lane_max(float16 x) { return -bc6h_lane_min(-x); }

// The interpolation weight (of 64) of index k (0 .. steps - 1) per lane: kBc6hW4 or kBc6hW3. 64 k / (steps - 1) is
// never within 1/30 of a half integer, so the rounding is exact.
inline int16 bc6h_lane_weight(int16 k, int steps) {
  return convert_int16(convert_float16(k) * (64.0f / (float)(steps - 1)) + 0.5f);
}

// Endpoints a, b (in t) of the texels in `mask`, anchor texel nearer a, refitted `refits` times; returns the
// weighted residual of the unquantised fit (the sum of W |t - line|^2, the texels snapped to 16 or 8 steps).
// All 16 texels at once, as vectors (lanes: texels), those outside the mask weighing 0.
float bc6h_fit(const Bc6hTexels* px, uint mask, int anchor, int steps, int refits, float a[3], float b[3]) {
  const int16 lane = BC6H_LANE;
  const int16 in = (((int16)mask >> lane) & 1) != 0;
  const float16 w = select((float16)0.0f, px->lw, in);
  const float sw = bc6h_lane_sum(w);
  float mean[3];
  float16 dt[3];
  for (int c = 0; c < 3; ++c) {
    mean[c] = bc6h_lane_sum(w * px->lt[c]) / sw;
    dt[c] = select((float16)0.0f, px->lt[c] - mean[c], in);
  }
  const float cov[6] = {bc6h_lane_sum(dt[0] * dt[0]), bc6h_lane_sum(dt[0] * dt[1]), bc6h_lane_sum(dt[0] * dt[2]),
                        bc6h_lane_sum(dt[1] * dt[1]), bc6h_lane_sum(dt[1] * dt[2]), bc6h_lane_sum(dt[2] * dt[2])};
  float ax[3] = {1.0f, 1.0f, 1.0f};
  for (int it = 0; it < 4; ++it) {
    const float x = cov[0] * ax[0] + cov[1] * ax[1] + cov[2] * ax[2];
    const float y = cov[1] * ax[0] + cov[3] * ax[1] + cov[4] * ax[2];
    const float z = cov[2] * ax[0] + cov[4] * ax[1] + cov[5] * ax[2];
    const float n = fmax(fmax(fabs(x), fabs(y)), fabs(z));
    if (n <= 1e-12f) break;
    ax[0] = x / n; ax[1] = y / n; ax[2] = z / n;
  }
  const float an = rsqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
  for (int c = 0; c < 3; ++c) ax[c] *= an;
  const float16 p = dt[0] * ax[0] + dt[1] * ax[1] + dt[2] * ax[2];
  float pmin = bc6h_lane_min(select((float16)1e30f, p, in)), pmax = bc6h_lane_max(select((float16)-1e30f, p, in));
  const float panchor = bc6h_lane_sum(select((float16)0.0f, p, lane == anchor));
  if (panchor - pmin > pmax - panchor) { const float s = pmin; pmin = pmax; pmax = s; }
  for (int c = 0; c < 3; ++c) { a[c] = mean[c] + ax[c] * pmin; b[c] = mean[c] + ax[c] * pmax; }
  const int16 top = select((int16)(steps - 1), (int16)(steps / 2 - 1), lane == anchor);
  float residual = 0.0f;
  for (int pass = 0; pass <= refits; ++pass) {
    // Each texel's step along a -> b, then the least-squares endpoints for those steps.
    const float d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const float dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const float16 t = dd > 0.0f ? ((px->lt[0] - a[0]) * d[0] + (px->lt[1] - a[1]) * d[1] +
                                   (px->lt[2] - a[2]) * d[2]) / dd : (float16)0.0f;
    const int16 k = clamp(convert_int16_sat(t * (float)(steps - 1) + 0.5f), (int16)0, top);
    const float16 al = convert_float16(bc6h_lane_weight(k, steps)) * (1.0f / 64.0f), be = 1.0f - al;
    float16 err2 = 0.0f;
    for (int c = 0; c < 3; ++c) {
      const float16 e = px->lt[c] - (be * a[c] + al * b[c]);
      err2 += e * e;
    }
    residual = bc6h_lane_sum(w * err2);
    if (pass == refits) break;
    float ra[3], rb[3];
    for (int c = 0; c < 3; ++c) ra[c] = bc6h_lane_sum(w * be * px->lt[c]), rb[c] = bc6h_lane_sum(w * al * px->lt[c]);
    const float s00 = bc6h_lane_sum(w * be * be), s01 = bc6h_lane_sum(w * be * al), s11 = bc6h_lane_sum(w * al * al);
    const float det = s00 * s11 - s01 * s01;
    if (fabs(det) <= 1e-6f * s00 * s11) break;
    for (int c = 0; c < 3; ++c) {
      a[c] = clamp((ra[c] * s11 - rb[c] * s01) / det, 0.0f, 65535.0f);
      b[c] = clamp((rb[c] * s00 - ra[c] * s01) / det, 0.0f, 65535.0f);
    }
  }
  return residual;
}

typedef struct {
  int full[4][3];  // endpoints at the mode's endpoint bits, as a decoder sees them after undoing the transform
  int q[12];       // endpoints as stored: endpoint e channel c at e * 3 + c (deltas in two's complement)
  int idx[16];
  float err;
} Bc6hCandidate;

// The palette of candidate c in mode m as a decoder decodes it: entry i of region r at pal[r][i].
void bc6h_palette(int m, const Bc6hCandidate* c, float pal[2][16][3]) {
  const int eb = kBc6hModes[m][3], steps = kBc6hModes[m][1] == 2 ? 8 : 16;
  for (int r = 0; r < kBc6hModes[m][1]; ++r)
    for (int ch = 0; ch < 3; ++ch) {
      const int ua = bc6h_unquantize(c->full[2 * r][ch], eb), ub = bc6h_unquantize(c->full[2 * r + 1][ch], eb);
      for (int i = 0; i < steps; ++i) {
        const int w = steps == 16 ? kBc6hW4[i] : kBc6hW3[i];
        pal[r][i][ch] = bc6h_half_to_float((((64 - w) * ua + w * ub + 32) >> 6) * 31 >> 6);
      }
    }
}

// A texel's error E against palette entry p.
inline float bc6h_texel_error(const Bc6hTexels* px, int i, const float p[3], float* dy) {
  const float d0 = p[0] - px->v[i][0], d1 = p[1] - px->v[i][1], d2 = p[2] - px->v[i][2];
  *dy = 0.2126f * d0 + 0.7152f * d1 + 0.0722f * d2;
  return BC6H_LUMA * *dy * *dy + px->wc[i] * (d0 * d0 + d1 * d1 + d2 * d2);
}

// Keeps the block's mean luminance within BC6H_MEAN of the float block's: while the decoded sum of Y is off by more,
// moves the one index by one step that brings it nearer at the least cost in E per unit; the endpoints stay.
void bc6h_balance(const Bc6hTexels* px, int m, uint partition, int anchor, Bc6hCandidate* c) {
  const int regions = kBc6hModes[m][1], steps = regions == 2 ? 8 : 16;
  float pal[2][16][3], e[16], dy[16], sum = 0.0f;
  bc6h_palette(m, c, pal);
  for (int i = 0; i < 16; ++i) {
    e[i] = bc6h_texel_error(px, i, pal[(partition >> i) & 1u][c->idx[i]], &dy[i]);
    sum += dy[i];
  }
  for (int it = 0; it < 16 && fabs(sum) > BC6H_MEAN * px->ysum; ++it) {
    float bestCost = 3.4e38f, bestE = 0.0f, bestD = 0.0f;
    int bi = -1, bk = 0;
    for (int i = 0; i < 16; ++i) {
      const int r = (partition >> i) & 1u;
      const int top = (i == 0 || (regions == 2 && i == anchor)) ? steps / 2 : steps;
      const int k = c->idx[i] + (sum > 0.0f ? -1 : 1);  // palettes need not be ordered by Y: checked below
      if (k < 0 || k >= top) continue;
      float d;
      const float ek = bc6h_texel_error(px, i, pal[r][k], &d);
      const float gain = fabs(sum) - fabs(sum - dy[i] + d);
      if (gain <= 0.0f) continue;
      const float cost = (ek - e[i]) / gain;
      if (cost < bestCost) { bestCost = cost; bi = i; bk = k; bestE = ek; bestD = d; }
    }
    if (bi < 0) break;
    sum += bestD - dy[bi];
    c->idx[bi] = bk, e[bi] = bestE, dy[bi] = bestD;
  }
}

// Whether every delta of the endpoints `full` fits mode m's delta bits (always in a mode without the transform).
int bc6h_deltas_fit(int m, int full[4][3]) {
  if (!kBc6hModes[m][2]) return 1;
  for (int ch = 0; ch < 3; ++ch) {
    const int db = kBc6hModes[m][4 + ch];
    for (int k = 1; k < 2 * kBc6hModes[m][1]; ++k) {
      const int delta = full[k][ch] - full[0][ch];
      if (delta < -(1 << (db - 1)) || delta > (1 << (db - 1)) - 1) return 0;
    }
  }
  return 1;
}

// Mode m's stored fields c->q of the endpoints c->full (whose deltas fit).
void bc6h_store(int m, Bc6hCandidate* c) {
  const int transformed = kBc6hModes[m][2];
  for (int ch = 0; ch < 3; ++ch) {
    const int db = kBc6hModes[m][4 + ch];
    c->q[ch] = c->full[0][ch];
    for (int k = 1; k < 2 * kBc6hModes[m][1]; ++k) {
      const int delta = c->full[k][ch] - c->full[0][ch];
      c->q[k * 3 + ch] = transformed ? delta & ((1 << db) - 1) : c->full[k][ch];
    }
  }
}

// Channel ch of each texel's first and second endpoint (its region's) in candidate c of mode m, unquantised; lanes
// are texels, `second` selects the second region's (-1 where a texel is in it).
void bc6h_lane_ends(int m, const Bc6hCandidate* c, int16 second, int ch, int16* ua, int16* ub) {
  const int eb = kBc6hModes[m][3];
  const int16 a0 = (int16)bc6h_unquantize(c->full[0][ch], eb), b0 = (int16)bc6h_unquantize(c->full[1][ch], eb);
  if (kBc6hModes[m][1] == 1) { *ua = a0; *ub = b0; return; }
  *ua = select(a0, (int16)bc6h_unquantize(c->full[2][ch], eb), second);
  *ub = select(b0, (int16)bc6h_unquantize(c->full[3][ch], eb), second);
}

// The value a decoder gives for interpolation weight w (of 64) between unquantised endpoints ua and ub, per lane.
inline float16 bc6h_lane_value(int16 ua, int16 ub, int16 w) {
  const int16 h = ((((64 - w) * ua + w * ub + 32) >> 6) * 31) >> 6;
  return select(convert_float16(h) * 5.9604644775390625e-08f, as_float16((h + (112 << 10)) << 13), h >= 0x400);
}

// The block's score (the sum of E over its texels plus the block mean's term) for endpoints ua, ub (lanes: texels,
// bc6h_lane_ends) with `steps` palette entries, of which texel i may use top[i]; every texel's index into idx. A
// texel's index is the one nearest its least-squares place along its region's line (E linearised in the
// unquantised domain) or its neighbours by the exact E, one either side, two in a block that spans a lot
// (px->far). All 16 texels at once, as vectors.
float bc6h_lane_score(const Bc6hTexels* px, int steps, int16 top, const int16 ua[3], const int16 ub[3], int16* idx) {
  float16 ge = 0.0f, gd = 0.0f, ved = 0.0f, vdd = 0.0f;
  for (int ch = 0; ch < 3; ++ch) {
    const float16 e = px->lt[ch] - convert_float16(ua[ch]), d = convert_float16(ub[ch] - ua[ch]);
    const float16 g = kBc6hLuma[ch] * px->lv[ch], v2 = px->lv[ch] * px->lv[ch];
    ge += g * e; gd += g * d; ved += v2 * e * d; vdd += v2 * d * d;
  }
  const float16 den = BC6H_LUMA * gd * gd + px->lwc * vdd;
  const float16 s = select((float16)0.0f, (BC6H_LUMA * ge * gd + px->lwc * ved) / den * (float)(steps - 1), den > 0.0f);
  const int16 k0 = clamp(convert_int16_sat(s + 0.5f), (int16)0, top - 1);
  const int reach = px->far ? 2 : 1;
  float16 best = 3.4e38f, bestDy = 0.0f;
  int16 bestK = 0;
  for (int dk = -reach; dk <= reach; ++dk) {
    const int16 k = k0 + dk;
    const int16 w = bc6h_lane_weight(clamp(k, 0, steps - 1), steps);
    const float16 d0 = bc6h_lane_value(ua[0], ub[0], w) - px->lv[0];
    const float16 d1 = bc6h_lane_value(ua[1], ub[1], w) - px->lv[1];
    const float16 d2 = bc6h_lane_value(ua[2], ub[2], w) - px->lv[2];
    const float16 dy = 0.2126f * d0 + 0.7152f * d1 + 0.0722f * d2;
    const float16 err = BC6H_LUMA * dy * dy + px->lwc * (d0 * d0 + d1 * d1 + d2 * d2);
    const int16 better = (k >= 0) & (k < top) & (err < best);
    best = select(best, err, better);
    bestDy = select(bestDy, dy, better);
    bestK = select(bestK, k, better);
  }
  *idx = bestK;
  // The block mean's error beyond BC6H_MEAN (bc6h_balance), weighed as BC6H_MEANW texels that far off each.
  const float over = fmax(fabs(bc6h_lane_sum(bestDy)) - BC6H_MEAN * px->ysum, 0.0f);
  return bc6h_lane_sum(best) + BC6H_MEANW * over * over;
}

// Which texels are in the second region of `partition` (-1) and how many palette entries each may use (the anchor
// texels' indices lose their top bit), for mode m.
inline int16 bc6h_lane_second(uint partition) {
  const int16 lane = BC6H_LANE;
  return -(((int16)partition >> lane) & 1);
}
inline int16 bc6h_lane_top(int m, int anchor) {
  const int16 lane = BC6H_LANE;
  const int steps = kBc6hModes[m][1] == 2 ? 8 : 16;
  const int16 halved = (lane == 0) | (kBc6hModes[m][1] == 2 ? lane == anchor : (int16)0);
  return select((int16)steps, (int16)(steps / 2), halved);
}

// Mode m with endpoints c->full: the stored fields, each texel's index and c->err, the block's score; 3.4e38 when a
// delta does not fit the mode.
void bc6h_score(const Bc6hTexels* px, int m, uint partition, int anchor, Bc6hCandidate* c) {
  c->err = 3.4e38f;
  if (!bc6h_deltas_fit(m, c->full)) return;
  bc6h_store(m, c);
  const int16 second = bc6h_lane_second(partition);
  int16 ua[3], ub[3], idx;
  for (int ch = 0; ch < 3; ++ch) bc6h_lane_ends(m, c, second, ch, &ua[ch], &ub[ch]);
  c->err = bc6h_lane_score(px, kBc6hModes[m][1] == 2 ? 8 : 16, bc6h_lane_top(m, anchor), ua, ub, &idx);
  vstore16(idx, 0, c->idx);
}

// Quantises the endpoints e (in the unquantised domain) for mode m, the deltas clamped to their range, and scores.
void bc6h_try_mode(const Bc6hTexels* px, int m, uint partition, int anchor, const float e[4][3], Bc6hCandidate* c) {
  const int regions = kBc6hModes[m][1], transformed = kBc6hModes[m][2], eb = kBc6hModes[m][3];
  for (int ch = 0; ch < 3; ++ch) {
    const int db = kBc6hModes[m][4 + ch], w = bc6h_quantize(e[0][ch], eb);
    c->full[0][ch] = w;
    for (int k = 1; k < 2 * regions; ++k) {
      const int q = bc6h_quantize(e[k][ch], eb);
      c->full[k][ch] = transformed ? w + clamp(q - w, max(-(1 << (db - 1)), -w), min((1 << (db - 1)) - 1, (1 << eb) - 1 - w)) : q;
    }
  }
  bc6h_score(px, m, partition, anchor, c);
}

// Coordinate descent on the quantised endpoints of c against the exact error: each endpoint channel moved by
// +-2, then +-1, where that lowers it; in a block spanning more than a factor 16 by +-2^(bits - 3) halving down to
// 1, two sweeps each, far enough to trade a dim endpoint for the bright texels. A move of endpoint k's channel ch
// changes only that channel of its region's endpoints, so only it is unquantised again; a move is undone when it
// does not lower the score, and c->q is stored once at the end. A step ends once a whole sweep of moves in a row has
// left c as it was.
void bc6h_refine(const Bc6hTexels* px, int m, uint partition, int anchor, int far, Bc6hCandidate* c) {
  const int ends = 2 * kBc6hModes[m][1], top = (1 << kBc6hModes[m][3]) - 1, steps = ends == 4 ? 8 : 16;
  const int16 second = bc6h_lane_second(partition), texelTop = bc6h_lane_top(m, anchor);
  int16 ua[3], ub[3], idx = vload16(0, c->idx);
  for (int ch = 0; ch < 3; ++ch) bc6h_lane_ends(m, c, second, ch, &ua[ch], &ub[ch]);
  for (int step = far ? 1 << (kBc6hModes[m][3] - 3) : 2; step >= 1; step >>= 1) {
    // Moves tried in a row that left c as it was: once they are a whole sweep's (6 per endpoint), every further one
    // of this step is one of them again.
    int unchanged = 0;
    for (int pass = 0; pass < (far ? 2 : 1); ++pass) {
      bool moved = false;
      for (int k = 0; k < ends; ++k)
        for (int ch = 0; ch < 3; ++ch)
          for (int s = -step; s <= step && unchanged < 6 * ends; s += 2 * step, ++unchanged) {
            const int v = c->full[k][ch] + s;
            if (v < 0 || v > top) continue;
            c->full[k][ch] = v;
            if (!bc6h_deltas_fit(m, c->full)) { c->full[k][ch] = v - s; continue; }
            const int16 keepA = ua[ch], keepB = ub[ch];
            bc6h_lane_ends(m, c, second, ch, &ua[ch], &ub[ch]);
            int16 trial;
            const float err = bc6h_lane_score(px, steps, texelTop, ua, ub, &trial);
            if (err < c->err) c->err = err, idx = trial, moved = true, unchanged = -1;
            else c->full[k][ch] = v - s, ua[ch] = keepA, ub[ch] = keepB;
          }
      if (!moved) break;
    }
  }
  vstore16(idx, 0, c->idx);
  bc6h_store(m, c);
}

inline void bc6h_put(uint out[4], int* pos, uint value, int bits) {
  for (int b = 0; b < bits; ++b, ++*pos) out[*pos >> 5] |= ((value >> b) & 1u) << (*pos & 31);
}

// The 128 bits of candidate c in mode m, the header laid out by `layout` (host/io/bc6h_decoder.h, bc6hHeaderLayout).
uint4 bc6h_pack(global const uchar* layout, int m, int shape, int anchor, const Bc6hCandidate* c) {
  uint out[4] = {0u, 0u, 0u, 0u};
  const int regions = kBc6hModes[m][1], headerBits = regions == 2 ? 82 : 65;
  int pos = 0;
  for (; pos < headerBits; ++pos) {
    const int code = layout[m * 82 + pos], field = code >> 4, bit = code & 15;
    uint v = 0u;
    if (field < 12) v = (uint)c->q[field] >> bit;
    else if (field == 12) v = (uint)shape >> bit;
    else if (field == 13) v = (uint)kBc6hModes[m][0] >> bit;
    out[pos >> 5] |= (v & 1u) << (pos & 31);
  }
  const int ib = regions == 2 ? 3 : 4;
  for (int i = 0; i < 16; ++i) bc6h_put(out, &pos, (uint)c->idx[i], (i == 0 || (regions == 2 && i == anchor)) ? ib - 1 : ib);
  return (uint4)(out[0], out[1], out[2], out[3]);
}

// The 4 x 4 texels of block (bx, by) of image im (bc6h_encode), a partial block repeating the image's last column and
// row: their values, targets and weights; *energy, the block's sum of E at zero. Returns how many channel values
// inside the image were clamped.
uint bc6h_load(global const float* rgb, int4 im, int bx, int by, Bc6hTexels* px, float* energy) {
  uint nclamped = 0u;
  float t[3][16], w[16], top = 0.0f;
  for (int i = 0; i < 16; ++i) {
    const int x = min(bx * 4 + (i & 3), im.y - 1), y = min(by * 4 + (i >> 2), im.z - 1);
    const bool inside = bx * 4 + (i & 3) < im.y && by * 4 + (i >> 2) < im.z;
    float m = 0.0f;
    for (int c = 0; c < 3; ++c) {
      const float raw = rgb[((size_t)im.x + (size_t)y * im.y + x) * 3 + c];
      const float v = clamp(raw, 0.0f, 65504.0f);
      if (inside && !(raw >= 0.0f && raw <= 65504.0f)) ++nclamped;
      px->v[i][c] = v;
      t[c][i] = (bc6h_half_bits(v) + 0.5f) * (64.0f / 31.0f);
      m = fmax(m, v);
    }
    w[i] = m;
    top = fmax(top, m);
  }
  float lo = 3.4e38f;
  *energy = 0.0f;
  for (int i = 0; i < 16; ++i) lo = fmin(lo, w[i]);
  // A block spanning more than a factor 16 may need its endpoints moved far from the fit (bc6h_refine).
  px->far = top > 16.0f * lo;
  for (int i = 0; i < 16; ++i) {
    const float r = top / (w[i] + clamp(BC6H_REL * BC6H_FALL * lo / top, BC6H_REL_SUN, BC6H_REL) * top + 1e-30f);
    px->wc[i] = BC6H_CHROMA * fmin(r * r, BC6H_RELMAX);
    const float y = 0.2126f * px->v[i][0] + 0.7152f * px->v[i][1] + 0.0722f * px->v[i][2];
    *energy += BC6H_LUMA * y * y;
    for (int c = 0; c < 3; ++c) *energy += px->wc[i] * px->v[i][c] * px->v[i][c];
  }
  px->ysum = 0.0f;
  for (int i = 0; i < 16; ++i) px->ysum += 0.2126f * px->v[i][0] + 0.7152f * px->v[i][1] + 0.0722f * px->v[i][2];
  for (int i = 0; i < 16; ++i) w[i] = (w[i] + 0.03f * top) * (w[i] + 0.03f * top) + 1e-30f;
  float lanes[16];
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 16; ++i) lanes[i] = px->v[i][c];
    px->lv[c] = vload16(0, lanes);
    px->lt[c] = vload16(0, t[c]);
  }
  px->lw = vload16(0, w);
  px->lwc = vload16(0, px->wc);
  return nclamped;
}

// images: per image {first texel (RGB triples) in rgb, width, height, first block}; block_image: each block's image;
// count blocks (the range is rounded up to whole work groups).
kernel void bc6h_encode(global const float* rgb, global const int4* images, global const int* block_image,
                        global const uchar* layout, global const ushort* partitions, global const uchar* anchors,
                        int count, global uint4* blocks, global uint* clamped) {
  const int gid = get_global_id(0);
  if (gid >= count) return;
  const int4 im = images[block_image[gid]];
  const int inImage = gid - im.w, bw = (im.y + 3) / 4;
  const int bx = inImage % bw, by = inImage / bw;
  Bc6hTexels px;
  float energy;
  const uint nclamped = bc6h_load(rgb, im, bx, by, &px, &energy);
  const int far = px.far;
  Bc6hCandidate best, cand;
  int bestMode = 10, bestShape = 0, bestAnchor = 0;
  best.err = 3.4e38f;
  float e[4][3];
  bc6h_fit(&px, 0xFFFFu, 0, 16, 2, e[0], e[1]);
  for (int m = 10; m < 14; ++m) {
    bc6h_try_mode(&px, m, 0u, 0, e, &cand);
    if (cand.err < best.err) { best = cand; bestMode = m; }
  }
  if (best.err > BC6H_GOOD * energy) bc6h_refine(&px, bestMode, 0u, 0, far, &best);
  if (far || best.err > BC6H_TWO_T * energy) {
    // The two partitions whose unquantised fits leave the least residual, every two-region mode on each, the best
    // refined; it replaces the one-region block when its error is lower.
    const int tries = far ? BC6H_FAR_SHAPES : 2;
    float rank[BC6H_FAR_SHAPES];
    int shape[BC6H_FAR_SHAPES];
    for (int k = 0; k < tries; ++k) rank[k] = 3.4e38f, shape[k] = k;
    for (int s = 0; s < 32; ++s) {
      const uint p = partitions[s];
      float a[3], b[3];
      float res = bc6h_fit(&px, ~p & 0xFFFFu, 0, 8, 0, a, b);
      if (res < rank[tries - 1]) res += bc6h_fit(&px, p, anchors[s], 8, 0, a, b);  // else it ranks out either way
      int at = s;
      for (int k = 0; k < tries; ++k)  // insert into the ranking, best first
        if (res < rank[k]) {
          const float rr = rank[k]; const int ss = shape[k];
          rank[k] = res, shape[k] = at, res = rr, at = ss;
        }
    }
    Bc6hCandidate two;
    two.err = 3.4e38f;
    int twoMode = 0, twoShape = 0;
    for (int k = 0; k < tries; ++k) {
      const int s = shape[k];
      const uint p = partitions[s];
      bc6h_fit(&px, ~p & 0xFFFFu, 0, 8, 2, e[0], e[1]);
      bc6h_fit(&px, p, anchors[s], 8, 2, e[2], e[3]);
      for (int m = 0; m < 10; ++m) {
        bc6h_try_mode(&px, m, p, anchors[s], e, &cand);
        if (cand.err < two.err) { two = cand; twoMode = m; twoShape = s; }
      }
    }
    if (two.err < 3.4e38f) bc6h_refine(&px, twoMode, partitions[twoShape], anchors[twoShape], far, &two);
    if (two.err < best.err) { best = two; bestMode = twoMode; bestShape = twoShape; bestAnchor = anchors[twoShape]; }
  }
  bc6h_balance(&px, bestMode, bestMode < 10 ? partitions[bestShape] : 0u, bestAnchor, &best);
  blocks[gid] = bc6h_pack(layout, bestMode, bestShape, bestAnchor, &best);
  clamped[gid] = nclamped;
}
