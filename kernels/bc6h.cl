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
// luminance error, wc = 0.03 min((max m / (m_i + f max m))^2, 10^4) with f = 0.05, or 0.005 in a block that spans
// more than a factor 1000 (a sun and its sky): an RGB term that a dim texel beside a bright one weighs up to 400
// (beside a sun 10^4) times more, so that its colour holds without giving up the bright texels' luminance). The
// index searched is the one nearest the texel's least-squares place along the line (that E, linearised in the
// unquantised domain) and its neighbours, one either side (two in a block that spans more than a factor 16). The
// block's score is the sum of E plus 4 (dS)^2, dS the amount by which the decoded block's sum of Y misses the
// float block's by more than 2%: so the block's mean (its light) holds. The best of the one-region modes (11..14)
// is refined by a descent on its quantised endpoints (bc6h_refine) unless it is within 0.2% rms; where it is above
// 2% rms, or the block spans more than a factor 16, the two-region modes 1..10 are tried on the partitions whose
// unquantised fits leave the least weighted residual (the best 4 in a block that spans more than a factor 16, else
// 2; all 32 measured no better); the best of them refined too, and the block keeps the lower score. Last,
// bc6h_balance moves single indices by one step while the block's mean is off by more than 2%.
// For speed, without changing a bit: a score stops summing once it reaches the one it must beat (its terms are not
// negative, so it could only lose), and the descent decodes and picks again only what a move changes (one channel
// of one region's palette, that region's texels), keeping the other texels' picks and summing in the same order.
// Values outside [0, 65504] are clamped (negatives to 0); each clamped channel value is counted.

// The score's weights (E above): luminance, RGB, the RGB term's floor (in a sun's block: one spanning BC6H_SUN) and
// cap (wc); the squared error (relative to the block's sum of E at zero) past which two regions are tried, and under
// which the one-region descent is skipped; the block mean's tolerance and weight; the partitions tried in a block
// spanning more than a factor 16.
#define BC6H_LUMA 1.0f
#define BC6H_CHROMA 0.03f
#define BC6H_REL 0.05f
#define BC6H_REL_SUN 0.005f
#define BC6H_SUN 1000.0f
#define BC6H_RELMAX 1e4f
#define BC6H_TWO_T 4e-4f
#define BC6H_GOOD 4e-6f
#define BC6H_MEAN 0.02f
#define BC6H_MEANW 4.0f
#define BC6H_FAR_SHAPES 4
constant float kBc6hLuma[3] = {0.2126f, 0.7152f, 0.0722f};
constant int kBc6hW3[8] = {0, 9, 18, 27, 37, 46, 55, 64};
constant int kBc6hW4[16] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};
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
  float t[16][3];  // their targets in the unquantised domain
  float w[16];     // least-squares weights
  float wc[16];    // the weight of a texel's RGB error beside its luminance error
  int far;         // the block spans more than a factor 16
  float ysum;      // the block's sum of luminance
} Bc6hTexels;

// Endpoints a, b (in t) of the texels in `mask`, anchor texel nearer a, refitted `refits` times; returns the
// weighted residual of the unquantised fit (the sum of W |t - line|^2, the texels snapped to 16 or 8 steps).
float bc6h_fit(const Bc6hTexels* px, uint mask, int anchor, int steps, int refits, float a[3], float b[3]) {
  float sw = 0.0f, mean[3] = {0.0f, 0.0f, 0.0f};
  for (int i = 0; i < 16; ++i)
    if ((mask >> i) & 1u) {
      sw += px->w[i];
      for (int c = 0; c < 3; ++c) mean[c] += px->w[i] * px->t[i][c];
    }
  for (int c = 0; c < 3; ++c) mean[c] /= sw;
  float cov[6] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  for (int i = 0; i < 16; ++i)
    if ((mask >> i) & 1u) {
      const float d0 = px->t[i][0] - mean[0], d1 = px->t[i][1] - mean[1], d2 = px->t[i][2] - mean[2];
      cov[0] += d0 * d0; cov[1] += d0 * d1; cov[2] += d0 * d2; cov[3] += d1 * d1; cov[4] += d1 * d2; cov[5] += d2 * d2;
    }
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
  float pmin = 1e30f, pmax = -1e30f, panchor = 0.0f;
  for (int i = 0; i < 16; ++i)
    if ((mask >> i) & 1u) {
      const float p = (px->t[i][0] - mean[0]) * ax[0] + (px->t[i][1] - mean[1]) * ax[1] + (px->t[i][2] - mean[2]) * ax[2];
      pmin = fmin(pmin, p); pmax = fmax(pmax, p);
      if (i == anchor) panchor = p;
    }
  if (panchor - pmin > pmax - panchor) { const float s = pmin; pmin = pmax; pmax = s; }
  for (int c = 0; c < 3; ++c) { a[c] = mean[c] + ax[c] * pmin; b[c] = mean[c] + ax[c] * pmax; }
  float residual = 0.0f;
  for (int pass = 0; pass <= refits; ++pass) {
    // Each texel's step along a -> b, then the least-squares endpoints for those steps.
    float d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const float dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    float s00 = 0.0f, s01 = 0.0f, s11 = 0.0f, ra[3] = {0.0f, 0.0f, 0.0f}, rb[3] = {0.0f, 0.0f, 0.0f};
    residual = 0.0f;
    for (int i = 0; i < 16; ++i)
      if ((mask >> i) & 1u) {
        const float p = dd > 0.0f ? ((px->t[i][0] - a[0]) * d[0] + (px->t[i][1] - a[1]) * d[1] +
                                     (px->t[i][2] - a[2]) * d[2]) / dd : 0.0f;
        const int top = (i == anchor) ? steps / 2 - 1 : steps - 1;
        const int k = clamp((int)(p * (float)(steps - 1) + 0.5f), 0, top);
        const float al = (float)(steps == 16 ? kBc6hW4[k] : kBc6hW3[k]) * (1.0f / 64.0f), be = 1.0f - al;
        const float wi = px->w[i];
        s00 += wi * be * be; s01 += wi * be * al; s11 += wi * al * al;
        for (int c = 0; c < 3; ++c) {
          ra[c] += wi * be * px->t[i][c];
          rb[c] += wi * al * px->t[i][c];
          const float e = px->t[i][c] - (be * a[c] + al * b[c]);
          residual += wi * e * e;
        }
      }
    if (pass == refits) break;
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

// Region r's channel ch of candidate c's palette in mode m as a decoder decodes it, and of the region's line (first
// endpoint, direction) in the unquantised domain.
void bc6h_palette_channel(int m, const Bc6hCandidate* c, int r, int ch, float pal[2][16][3], float lineA[2][3],
                          float lineD[2][3]) {
  const int eb = kBc6hModes[m][3], steps = kBc6hModes[m][1] == 2 ? 8 : 16;
  const int ua = bc6h_unquantize(c->full[2 * r][ch], eb), ub = bc6h_unquantize(c->full[2 * r + 1][ch], eb);
  lineA[r][ch] = (float)ua;
  lineD[r][ch] = (float)(ub - ua);
  for (int i = 0; i < steps; ++i) {
    const int w = steps == 16 ? kBc6hW4[i] : kBc6hW3[i];
    pal[r][i][ch] = bc6h_half_to_float((((64 - w) * ua + w * ub + 32) >> 6) * 31 >> 6);
  }
}

// The palette of candidate c in mode m as a decoder decodes it, and each region's line.
void bc6h_palette(int m, const Bc6hCandidate* c, float pal[2][16][3], float lineA[2][3], float lineD[2][3]) {
  for (int r = 0; r < kBc6hModes[m][1]; ++r)
    for (int ch = 0; ch < 3; ++ch) bc6h_palette_channel(m, c, r, ch, pal, lineA, lineD);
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
  float pal[2][16][3], lineA[2][3], lineD[2][3], e[16], dy[16], sum = 0.0f;
  bc6h_palette(m, c, pal, lineA, lineD);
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

// Texel i's index among the `top` entries of its region's palette p (line a + s d): the one nearest the texel's
// least-squares place along the line (E linearised in the unquantised domain) or its neighbours by the exact E, one
// either side, two in a block that spans a lot (px->far). Returns its E; its index and dY in idx, dy.
float bc6h_pick(const Bc6hTexels* px, int i, int steps, int top, float p[16][3], const float a[3],
                const float d[3], int* idx, float* dy) {
  float ge = 0.0f, gd = 0.0f, ved = 0.0f, vdd = 0.0f;
  for (int ch = 0; ch < 3; ++ch) {
    const float e = px->t[i][ch] - a[ch], dc = d[ch], g = kBc6hLuma[ch] * px->v[i][ch];
    const float v2 = px->v[i][ch] * px->v[i][ch];
    ge += g * e; gd += g * dc; ved += v2 * e * dc; vdd += v2 * dc * dc;
  }
  const float den = BC6H_LUMA * gd * gd + px->wc[i] * vdd;
  const float s = den > 0.0f ? (BC6H_LUMA * ge * gd + px->wc[i] * ved) / den * (float)(steps - 1) : 0.0f;
  const int k0 = clamp((int)(s + 0.5f), 0, top - 1);
  const int kLo = max(k0 - (px->far ? 2 : 1), 0), kHi = min(k0 + (px->far ? 2 : 1), top - 1);
  float best = 3.4e38f, bestDy = 0.0f;
  int bi = 0;
  for (int k = kLo; k <= kHi; ++k) {
    float dk;
    const float ek = bc6h_texel_error(px, i, p[k], &dk);
    if (ek < best) { best = ek; bi = k; bestDy = dk; }
  }
  *idx = bi;
  *dy = bestDy;
  return best;
}

// The block's score (the sum of E and the block mean's term) with palette pal: the texels of region `redo` (every
// texel when redo < 0) pick their index afresh into idx, e (their E) and dy, the others keep what is there. Summed
// in texel order; 3.4e38 as soon as the sum of E reaches `bound`, which the score then cannot be below (the terms
// are not negative, so the rounded sums only grow).
float bc6h_sum(const Bc6hTexels* px, int m, uint partition, int anchor, float pal[2][16][3], float lineA[2][3],
               float lineD[2][3], int redo, float bound, int idx[16], float e[16], float dy[16]) {
  const int regions = kBc6hModes[m][1], steps = regions == 2 ? 8 : 16;
  float err = 0.0f, sumDy = 0.0f;
  for (int i = 0; i < 16; ++i) {
    const int r = (partition >> i) & 1u;
    if (redo < 0 || r == redo) {
      const int top = (i == 0 || (regions == 2 && i == anchor)) ? steps / 2 : steps;
      e[i] = bc6h_pick(px, i, steps, top, pal[r], lineA[r], lineD[r], &idx[i], &dy[i]);
    }
    err += e[i];
    sumDy += dy[i];
    if (err >= bound) return 3.4e38f;
  }
  // The block mean's error beyond BC6H_MEAN (bc6h_balance), weighed as BC6H_MEANW texels that far off each.
  const float over = fmax(fabs(sumDy) - BC6H_MEAN * px->ysum, 0.0f);
  return err + BC6H_MEANW * over * over;
}

// Mode m with endpoints c->full: the stored fields, the palette decoded as a decoder does, each texel's index;
// c->err is the block's score, or 3.4e38 when a delta does not fit the mode or the score is not below `bound` (c->idx
// then incomplete).
void bc6h_score(const Bc6hTexels* px, int m, uint partition, int anchor, float bound, Bc6hCandidate* c) {
  c->err = 3.4e38f;
  if (!bc6h_deltas_fit(m, c->full)) return;
  bc6h_store(m, c);
  float pal[2][16][3], lineA[2][3], lineD[2][3], e[16], dy[16];
  bc6h_palette(m, c, pal, lineA, lineD);
  c->err = bc6h_sum(px, m, partition, anchor, pal, lineA, lineD, -1, bound, c->idx, e, dy);
}

// Quantises the endpoints e (in the unquantised domain) for mode m, the deltas clamped to their range, and scores
// (against `bound`: bc6h_score).
void bc6h_try_mode(const Bc6hTexels* px, int m, uint partition, int anchor, const float e[4][3], float bound,
                   Bc6hCandidate* c) {
  const int regions = kBc6hModes[m][1], transformed = kBc6hModes[m][2], eb = kBc6hModes[m][3];
  for (int ch = 0; ch < 3; ++ch) {
    const int db = kBc6hModes[m][4 + ch], w = bc6h_quantize(e[0][ch], eb);
    c->full[0][ch] = w;
    for (int k = 1; k < 2 * regions; ++k) {
      const int q = bc6h_quantize(e[k][ch], eb);
      c->full[k][ch] = transformed ? w + clamp(q - w, max(-(1 << (db - 1)), -w), min((1 << (db - 1)) - 1, (1 << eb) - 1 - w)) : q;
    }
  }
  bc6h_score(px, m, partition, anchor, bound, c);
}

// Coordinate descent on the quantised endpoints of c against the exact error: each endpoint channel moved by
// +-2, then +-1, where that lowers it; in a block spanning more than a factor 16 by +-2^(bits - 3) halving down to
// 1, two sweeps each, far enough to trade a dim endpoint for the bright texels. A move of endpoint k's channel ch
// changes only that channel of region k / 2's palette, so only it is decoded again and only that region's texels
// pick again (bc6h_sum; the others keep their index and E); a move is undone in place when it does not lower the
// score, and c->q is stored once at the end. A step ends once a whole sweep of moves in a row has left c as it was.
void bc6h_refine(const Bc6hTexels* px, int m, uint partition, int anchor, int far, Bc6hCandidate* c) {
  const int ends = 2 * kBc6hModes[m][1], top = (1 << kBc6hModes[m][3]) - 1, steps = ends == 4 ? 8 : 16;
  float pal[2][16][3], lineA[2][3], lineD[2][3], e[16], dy[16];
  bc6h_palette(m, c, pal, lineA, lineD);
  bc6h_sum(px, m, partition, anchor, pal, lineA, lineD, -1, 3.4e38f, c->idx, e, dy);
  int tIdx[16];  // the trial's picks, equal to c's outside a trial
  float tE[16], tDy[16];
  for (int i = 0; i < 16; ++i) tIdx[i] = c->idx[i], tE[i] = e[i], tDy[i] = dy[i];
  for (int step = far ? 1 << (kBc6hModes[m][3] - 3) : 2; step >= 1; step >>= 1) {
    // Moves tried in a row that left c as it was: once they are a whole sweep's (6 per endpoint), every further one
    // of this step is one of them again.
    int unchanged = 0;
    for (int pass = 0; pass < (far ? 2 : 1); ++pass) {
      bool moved = false;
      for (int k = 0; k < ends; ++k)
        for (int ch = 0; ch < 3; ++ch)
          for (int s = -step; s <= step && unchanged < 6 * ends; s += 2 * step, ++unchanged) {
            const int v = c->full[k][ch] + s, r = k / 2;
            if (v < 0 || v > top) continue;
            c->full[k][ch] = v;
            if (!bc6h_deltas_fit(m, c->full)) { c->full[k][ch] = v - s; continue; }
            float keep[16];
            const float keepA = lineA[r][ch], keepD = lineD[r][ch];
            for (int j = 0; j < steps; ++j) keep[j] = pal[r][j][ch];
            bc6h_palette_channel(m, c, r, ch, pal, lineA, lineD);
            const float err = bc6h_sum(px, m, partition, anchor, pal, lineA, lineD, r, c->err, tIdx, tE, tDy);
            const bool better = err < c->err;
            if (better) c->err = err, moved = true, unchanged = -1;
            else {
              c->full[k][ch] = v - s;
              lineA[r][ch] = keepA, lineD[r][ch] = keepD;
              for (int j = 0; j < steps; ++j) pal[r][j][ch] = keep[j];
            }
            for (int i = 0; i < 16; ++i)  // keep the trial's picks, or undo them
              if (((partition >> i) & 1u) == r) {
                if (better) c->idx[i] = tIdx[i], e[i] = tE[i], dy[i] = tDy[i];
                else tIdx[i] = c->idx[i], tE[i] = e[i], tDy[i] = dy[i];
              }
          }
      if (!moved) break;
    }
  }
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
  uint nclamped = 0u;
  float top = 0.0f;
  for (int i = 0; i < 16; ++i) {
    const int x = min(bx * 4 + (i & 3), im.y - 1), y = min(by * 4 + (i >> 2), im.z - 1);
    const bool inside = bx * 4 + (i & 3) < im.y && by * 4 + (i >> 2) < im.z;
    float m = 0.0f;
    for (int c = 0; c < 3; ++c) {
      const float raw = rgb[((size_t)im.x + (size_t)y * im.y + x) * 3 + c];
      const float v = clamp(raw, 0.0f, 65504.0f);
      if (inside && !(raw >= 0.0f && raw <= 65504.0f)) ++nclamped;
      px.v[i][c] = v;
      px.t[i][c] = (bc6h_half_bits(v) + 0.5f) * (64.0f / 31.0f);
      m = fmax(m, v);
    }
    px.w[i] = m;
    top = fmax(top, m);
  }
  float energy = 0.0f, lo = 3.4e38f;
  for (int i = 0; i < 16; ++i) lo = fmin(lo, px.w[i]);
  // A block spanning more than a factor 16 may need its endpoints moved far from the fit (bc6h_refine).
  const int far = top > 16.0f * lo;
  px.far = far;
  for (int i = 0; i < 16; ++i) {
    const float r = top / (px.w[i] + (top > BC6H_SUN * lo ? BC6H_REL_SUN : BC6H_REL) * top + 1e-30f);
    px.wc[i] = BC6H_CHROMA * fmin(r * r, BC6H_RELMAX);
    const float y = 0.2126f * px.v[i][0] + 0.7152f * px.v[i][1] + 0.0722f * px.v[i][2];
    energy += BC6H_LUMA * y * y;
    for (int c = 0; c < 3; ++c) energy += px.wc[i] * px.v[i][c] * px.v[i][c];
  }
  px.ysum = 0.0f;
  for (int i = 0; i < 16; ++i) px.ysum += 0.2126f * px.v[i][0] + 0.7152f * px.v[i][1] + 0.0722f * px.v[i][2];
  for (int i = 0; i < 16; ++i) px.w[i] = (px.w[i] + 0.03f * top) * (px.w[i] + 0.03f * top) + 1e-30f;

  Bc6hCandidate best, cand;
  int bestMode = 10, bestShape = 0, bestAnchor = 0;
  best.err = 3.4e38f;
  float e[4][3];
  bc6h_fit(&px, 0xFFFFu, 0, 16, 2, e[0], e[1]);
  for (int m = 10; m < 14; ++m) {
    bc6h_try_mode(&px, m, 0u, 0, e, best.err, &cand);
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
        bc6h_try_mode(&px, m, p, anchors[s], e, two.err, &cand);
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
