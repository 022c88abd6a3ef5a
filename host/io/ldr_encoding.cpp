#include "io/ldr_encoding.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace envbake {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double luminance(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }

uint8_t toByte(double v) { return uint8_t(std::clamp(std::lround(v), 0L, 255L)); }

void checkPreset(const LdrPreset& p) {
  if (!std::isfinite(p.range) || p.range <= 0)
    throw std::runtime_error("LDR preset '" + p.name + "': range must be finite and > 0, not " + num(p.range));
  if (!std::isfinite(p.gamma) || p.gamma < 0.1 || p.gamma > 10)
    throw std::runtime_error("LDR preset '" + p.name + "': gamma must lie in [0.1, 10], not " + num(p.gamma));
  if (!(p.m_floor >= 0 && p.m_floor <= 1))
    throw std::runtime_error("LDR preset '" + p.name + "': m_floor must lie in [0, 1], not " + num(p.m_floor));
}

// The preset's gamma as two tables of its 256 byte values, so that no texel pays for a pow: decode[C] = (C / 255)^gamma,
// and up[k] = ((k - 0.5) / 255)^gamma, the linear value from which the byte k (rounded to nearest, halves up, as
// lround) encodes a v in [0, 1]. The byte of v is then the count of up[1..255] at or below it: the same byte as
// lround(255 v^(1 / gamma)) but where v lies within rounding of a half step.
struct GammaTables {
  double decode[256], up[256];
  explicit GammaTables(double gamma) {
    for (int k = 0; k < 256; ++k) {
      decode[k] = gamma == 1.0 ? k / 255.0 : std::pow(k / 255.0, gamma);
      up[k] = k == 0 ? 0.0 : std::pow((k - 0.5) / 255.0, gamma);
    }
  }
  uint8_t encode(double v) const { return uint8_t(std::upper_bound(up + 1, up + 256, v) - (up + 1)); }
};

// One texel, both ways. Encoding in double; the decode is the formula of the header.
void encodeTexel(const LdrPreset& p, const GammaTables& g, const double lin[3], uint8_t out[4]) {
  if (p.encoding == LdrEncoding::Rgbm) {
    const double invG = 1.0 / p.gamma;
    double v[3];
    for (int c = 0; c < 3; ++c) v[c] = p.gamma == 1.0 ? lin[c] : std::pow(lin[c], invG);
    const double m = std::max({v[0], v[1], v[2]}) / p.range;
    const double a = std::clamp(std::ceil(std::min(std::max(m, p.m_floor), 1.0) * 255.0), 1.0, 255.0);
    const double scale = p.range * a / 255.0;
    for (int c = 0; c < 3; ++c) out[c] = toByte(v[c] / scale * 255.0);
    out[3] = uint8_t(a);
  } else {
    const double l = std::max({lin[0], lin[1], lin[2]});
    const double q = l > 0 ? p.range / l : 255.0;  // may be +Inf for denormal l: clamped below
    const double d = std::clamp(std::floor(std::min(q, 255.0)), 1.0, 255.0);
    for (int c = 0; c < 3; ++c) {
      const double v = std::min(lin[c] * d / p.range, 1.0);
      out[c] = p.gamma == 1.0 ? toByte(v * 255.0) : g.encode(v);
    }
    out[3] = uint8_t(d);
  }
}

void decodeTexel(const LdrPreset& p, const GammaTables& g, const uint8_t in[4], double lin[3]) {
  const double a = in[3];
  for (int c = 0; c < 3; ++c) {
    if (p.encoding == LdrEncoding::Rgbm) {
      const double v = in[c] / 255.0 * (a / 255.0) * p.range;
      lin[c] = p.gamma == 1.0 ? v : std::pow(v, p.gamma);
    } else {
      lin[c] = a == 0 ? 0.0 : g.decode[in[c]] * p.range / a;
    }
  }
}

}  // namespace

const std::vector<PngPreset>& ldrNamedPresets() {
  using P = PngPreset;
  static const std::vector<PngPreset> presets{P::Karis, P::Three, P::Three16, P::PlayCanvas, P::Filament, P::Babylon};
  return presets;
}

LdrPreset ldrPreset(PngPreset preset) {
  constexpr LdrEncoding M = LdrEncoding::Rgbm, D = LdrEncoding::Rgbd;
  const std::string n = name(preset);
  switch (preset) {
    case PngPreset::Karis: return {n, M, 6.0, 2.2, 0.0};
    case PngPreset::Three: return {n, M, 7.0, 1.0, 0.0};
    case PngPreset::Three16: return {n, M, 16.0, 1.0, 0.0};
    case PngPreset::PlayCanvas: return {n, M, 8.0, 2.0, 0.0};
    case PngPreset::Filament: return {n, M, 16.0, 2.0, 1.0 / 16.0};
    case PngPreset::Babylon: return {n, D, 255.0, 2.2, 0.0};
    case PngPreset::ByEncoding:
    case PngPreset::Custom: break;
  }
  std::string known;
  for (PngPreset p : ldrNamedPresets()) known += (known.empty() ? "" : ", ") + std::string(name(p));
  throw std::runtime_error("LDR preset '" + n + "' is not a named one (known: " + known +
                           "; or custom with a range and a gamma)");
}

LdrPreset ldrCustomPreset(LdrEncoding encoding, double range, double gamma) {
  LdrPreset p{name(PngPreset::Custom), encoding, range, gamma, 0.0};
  checkPreset(p);
  return p;
}

std::string ldrDecodeFormula(const LdrPreset& p) {
  const std::string tail = ", C = byte/255";
  if (p.encoding == LdrEncoding::Rgbm) {
    std::string f = "C.rgb * C.a * " + num(p.range);
    f = p.gamma == 1.0 ? "linear = " + f : "linear = (" + f + ")^" + num(p.gamma);
    return f + tail;
  }
  const std::string rgb = p.gamma == 1.0 ? "C.rgb" : "C.rgb^" + num(p.gamma);
  const std::string scale = p.range == 255.0 ? "" : " * (" + num(p.range) + "/255)";
  return "linear = " + rgb + scale + " / C.a" + tail;
}

double ldrTop(const LdrPreset& p) { return p.encoding == LdrEncoding::Rgbm ? std::pow(p.range, p.gamma) : p.range; }

double ldrPrecisionFloor(const LdrPreset& p) {
  if (p.encoding == LdrEncoding::Rgbm) return std::pow(p.range * std::max(1.0 / 255.0, p.m_floor), p.gamma);
  return p.range / 255.0;
}

double ldrRangeNeeded(const LdrPreset& p, double maxLinear) {
  return p.encoding == LdrEncoding::Rgbm ? std::pow(maxLinear, 1.0 / p.gamma) : maxLinear;
}

double autoRange(double maxValue, double cap) {
  if (!std::isfinite(maxValue) || maxValue < 0)
    throw std::runtime_error("autoRange: the maximum must be finite and >= 0, not " + num(maxValue));
  if (!(cap >= 1)) throw std::runtime_error("autoRange: the cap must be >= 1, not " + num(cap));
  double r = 1.0;
  while (r < maxValue && r < cap) r *= 2.0;
  return std::min(r, cap);
}

LdrEncoded encodeLdr(const float* rgb, size_t texels, const LdrPreset& p) {
  checkPreset(p);
  LdrEncoded e;
  e.rgba.resize(texels * 4);
  const double floor = ldrPrecisionFloor(p);
  const GammaTables g(p.gamma);
  double totalY = 0, lostY = 0;
  for (size_t t = 0; t < texels; ++t) {
    double lin[3], dec[3];
    for (int c = 0; c < 3; ++c) {
      lin[c] = rgb[t * 3 + c];
      if (!std::isfinite(lin[c]) || lin[c] < 0)
        throw std::runtime_error("LDR encode: texel " + std::to_string(t) + " channel " + std::to_string(c) + " is " +
                                 num(lin[c]) + " (expects finite values >= 0)");
    }
    uint8_t* q = &e.rgba[t * 4];
    encodeTexel(p, g, lin, q);
    decodeTexel(p, g, q, dec);
    const double l = std::max({lin[0], lin[1], lin[2]});
    const double yIn = luminance(lin[0], lin[1], lin[2]);
    totalY += yIn;
    // Clipping is decided in the range's own units, exactly as the encoder sees it.
    const bool clipped = p.encoding == LdrEncoding::Rgbm ? ldrRangeNeeded(p, l) > p.range : l > p.range;
    double err = 0;
    for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(dec[c] - lin[c]));
    if (clipped) {
      ++e.clipped_texels;
      lostY += yIn - luminance(dec[0], dec[1], dec[2]);
    } else if (l >= floor) {
      ++e.in_range_texels;
      e.max_rel_error_in_range = std::max(e.max_rel_error_in_range, err / l);
    } else if (l > 0) {
      ++e.below_texels;
      e.max_abs_error_below = std::max(e.max_abs_error_below, err);
    }
  }
  e.energy_lost_fraction = totalY > 0 ? lostY / totalY : 0.0;
  return e;
}

void decodeLdr(const uint8_t* rgba, size_t texels, const LdrPreset& p, float* rgbOut) {
  checkPreset(p);
  const GammaTables g(p.gamma);
  for (size_t t = 0; t < texels; ++t) {
    double lin[3];
    decodeTexel(p, g, rgba + t * 4, lin);
    for (int c = 0; c < 3; ++c) rgbOut[t * 3 + c] = float(lin[c]);
  }
}

}  // namespace envbake
