// Inverse trigonometric functions (and a bound of sin) in a few multiply-adds; prepended to every kernel file after
// conventions.cl. PoCL's acos, asin, atan2 and sin cost more than the work around them where a kernel needs one per
// texel or per draw (OpenCL has no native_ form of the inverse ones). Each states its error bound, checked by
// tests/inverse_trig_test.cpp against the double-precision functions; the float rounding of the arithmetic comes on
// top (up to 4e-7 rad for results near pi, where a float step is 2.4e-7).

// acos on [-1, 1] within 2e-8 rad: Abramowitz and Stegun 4.4.46, sqrt(1 - x) times a degree-7 polynomial, on |x|.
inline float fast_acos(float x) {
  const float ax = fabs(x);
  const float p = 1.5707963050f + ax * (-0.2145988016f + ax * (0.0889789874f + ax * (-0.0501743046f +
                  ax * (0.0308918810f + ax * (-0.0170881256f + ax * (0.0066700901f + ax * -0.0012624911f))))));
  const float r = sqrt(1.0f - ax) * p;
  return x < 0.0f ? PI_F - r : r;
}

// asin on [-1, 1], within 2e-8 rad as fast_acos (absolute: near 0 the result keeps no more digits than pi / 2 does).
inline float fast_asin(float x) { return 0.5f * PI_F - fast_acos(x); }

// atan2(y, x) in [-pi, pi] within 2e-6 rad: a minimax polynomial for atan on [0, 1] and the octant's symmetries,
// pure arithmetic (a vectorised branch pays for both sides).
inline float fast_atan2(float y, float x) {
  const float ax = fabs(x), ay = fabs(y), mx = fmax(ax, ay);
  const float a = mx > 0.0f ? fmin(ax, ay) / mx : 0.0f, s = a * a;
  float t = a * (0.99997726f + s * (-0.33262347f + s * (0.19354346f + s * (-0.11643287f + s * (0.05265332f + s * -0.01172120f)))));
  t = ay > ax ? 0.5f * PI_F - t : t;
  t = x < 0.0f ? PI_F - t : t;
  return y < 0.0f ? -t : t;
}

// An upper bound of sin(r) for r >= 0: the Taylor series to r^9, whose remainder is negative. Within 1e-7 of sin(r)
// for r <= 1.1 (a cap around a texel of the one-texel cube face is about 0.96 rad).
inline float sin_upper(float r) {
  const float s = r * r;
  return r * (1.0f - s / 6.0f * (1.0f - s / 20.0f * (1.0f - s / 42.0f * (1.0f - s / 72.0f))));
}
