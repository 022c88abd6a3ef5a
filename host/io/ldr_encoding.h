// 8-bit RGBM and RGBD encodings of linear HDR RGB, with the named presets of the engines that decode them.
//
// Bytes R, G, B, A in 0..255; C = byte / 255 in [0, 1]. Two generic forms, each with a range and a gamma g:
//
//   RGBM  decode: linear = (C.rgb * C.a * range)^g          (g applies to the whole decoded value)
//         encode: v = linear^(1/g); m = max(v.r, v.g, v.b) / range;
//                 A = clamp(ceil(max(m, m_floor) * 255), 1, 255);  RGB = round(v / (range * A/255) * 255)
//         A is rounded UP, so range * A/255 >= max(v) and no RGB byte clips for m <= 1. m_floor (0 except
//         Filament) keeps A from falling below m_floor * 255; black gets the smallest A and RGB = 0.
//   RGBD  decode: linear = C.rgb^g * range / A               (A is the divider byte D; g applies to RGB only)
//         encode: l = max(linear.r, linear.g, linear.b); A = clamp(floor(range / l), 1, 255) (255 for black);
//                 RGB = round((linear * A / range)^(1/g) * 255)
//         A is rounded DOWN, so linear * A / range <= 1 and no RGB byte clips for l <= range.
//
// Values above the top (RGBM: m > 1, i.e. linear max > range^g; RGBD: l > range) clip per channel, as every
// engine's encoder does (its 8-bit store saturates): each channel decodes to min(value, top). They are counted.
//
// Presets (where their code was read; no code is copied):
//   karis       RGBM range 6,  g 2.2   Brian Karis, "RGBM color encoding", graphicrants.blogspot.com 2009/04:
//               decode 6 * rgb * a, applied to gamma-space colour, "a linear space range of 51.5" (= 6^2.2), as
//               quoted by the shader code that cites the post (Color_RGBMEncode / Color_RGBMDecode).
//   three       RGBM range 7,  g 1     three.js RGBM7Encoding (<= r135): encodings_pars_fragment.glsl.js
//               RGBMToLinear(value, 7.0) = value.rgb * value.a * maxRange; LinearToRGBM ceils M the same way.
//   three16     RGBM range 16, g 1     three.js RGBM16Encoding: RGBMToLinear(value, 16.0).
//   playcanvas  RGBM range 8,  g 2     PlayCanvas engine chunks decode.js decodeRGBM: c = (8 * a) * rgb;
//               return c * c. encode.js encodeRGBM: pow(x, 0.5) / 8, a = ceil(max(..., 1/255) * 255) / 255.
//   filament    RGBM range 16, g 2     Filament libs/image ColorTransform.h linearToRGBM / RGBMtoLinear:
//               sqrt, / 16, a = clamp(max, 1/16, 1) ceiled to 1/255 steps ("don't let M go below 1 in the
//               [0..16] range"), decode (rgb * a * 16)^2. So m_floor = 1/16 (A >= 16).
//   babylon     RGBD range 255, g 2.2  Babylon.js helperFunctions.fx toRGBD / fromRGBD (rgbdMaxRange = 255):
//               D = clamp(floor(max(255 / maxEps(max rgb), 1)) / 255, 0, 1); rgb = toGammaSpace(c * D), i.e.
//               pow(c * D, 1/2.2); decode toLinearSpace(rgb) / D = rgb^2.2 / D. The generic RGBD form above
//               with range 255 (three.js's RGBDToLinear is the same with g = 1: rgb * (range/255) / a).
//               Babylon engines created with useExactSrgbConversions use the sRGB curve instead of 2.2 in
//               toGammaSpace / toLinearSpace; this preset is the default (power 2.2) form.
//   custom      either form with the range and gamma given (ldrCustomPreset).
//
// Precision (g >= 1). Every channel lands within half an RGB step of its input, in v. RGBM: a texel whose
// m >= max(1/255, m_floor) has its largest RGB byte >= 255 * (A-1)/A >= 127.5, so its error relative to its
// largest channel is at most (1 + 0.5/127.5)^g - 1 (0.39 % linear, 0.86 % at g 2.2). Below that floor
// (ldrPrecisionFloor) the error is absolute: half a step, range * A/255 / 255 in v. RGBD: above range/255 the
// largest channel's v = l * A / range is > A/(A+1) >= 1/2, so the error is at most
// (1 + 0.5/(255 * 0.5^(1/g)))^g - 1 (0.59 % for babylon); below it A = 255 and RGBD is plain gamma-coded 8-bit.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "batch/settings_enums.h"

namespace envbake {

struct LdrPreset {
  std::string name;      // the preset's name (name(PngPreset)), for manifests and messages
  LdrEncoding encoding = LdrEncoding::Rgbm;
  double range = 1.0;    // RGBM: the top of C.rgb * C.a * range (before gamma); RGBD: the decoded linear top
  double gamma = 1.0;    // decode exponent (1 = linear)
  double m_floor = 0.0;  // RGBM only: the lowest multiplier written (Filament 1/16)
};

// The named presets above, in a fixed order (not custom, not by-encoding).
const std::vector<PngPreset>& ldrNamedPresets();
// A named preset; throws std::runtime_error for custom and by-encoding, listing the named ones.
LdrPreset ldrPreset(PngPreset preset);
// Either generic form with the given range and gamma, named "custom". Throws std::runtime_error on a range that is
// not finite and > 0, or a gamma outside [0.1, 10].
LdrPreset ldrCustomPreset(LdrEncoding encoding, double range, double gamma);

// The decode formula, spelled out with the preset's numbers, e.g.
// "linear = (C.rgb * C.a * 6)^2.2, C = byte/255".
std::string ldrDecodeFormula(const LdrPreset& p);

// The largest linear value that decodes without clipping: range^gamma (RGBM), range (RGBD).
double ldrTop(const LdrPreset& p);
// The linear max-channel value above which the relative-error bound of the header holds:
// (range * max(1/255, m_floor))^gamma (RGBM), range / 255 (RGBD).
double ldrPrecisionFloor(const LdrPreset& p);
// The value that the range has to cover for a map whose largest linear channel is maxLinear: the value in the
// range's own units, maxLinear^(1/gamma) for RGBM (the range applies after the inverse gamma) and maxLinear for
// RGBD (its divider is linear). Feed it to autoRange.
double ldrRangeNeeded(const LdrPreset& p, double maxLinear);
// The smallest power of two >= maxValue (at least 1), but never above cap: pass ldrRangeNeeded's value.
// Throws std::runtime_error on a non-finite or negative maxValue or a cap below 1.
double autoRange(double maxValue, double cap);

struct LdrEncoded {
  std::vector<uint8_t> rgba;          // texels * 4 bytes
  size_t clipped_texels = 0;          // texels above ldrTop (some channel clipped)
  double energy_lost_fraction = 0;    // sum over clipped texels of Y(input) - Y(decoded), / sum of Y(input)
  double max_rel_error_in_range = 0;  // over texels in [ldrPrecisionFloor, ldrTop]: max_c |dec - in| / max_c in
  size_t in_range_texels = 0;         // the texels that max_rel_error_in_range covers
  double max_abs_error_below = 0;     // over non-black texels below ldrPrecisionFloor: max_c |dec - in| (linear)
  size_t below_texels = 0;            // those texels
};
// Y = 0.2126 R + 0.7152 G + 0.0722 B; sums are plain texel sums (no solid-angle weight), in double.

// Encodes texels linear RGB floats (finite, >= 0; throws std::runtime_error naming the first texel that is not)
// into RGBA bytes and measures the round trip through decodeLdr.
LdrEncoded encodeLdr(const float* rgb, size_t texels, const LdrPreset& p);
// Decodes RGBA bytes to linear RGB floats with the preset's formula. An RGBD divider byte of 0 (never written by
// encodeLdr) decodes to black.
void decodeLdr(const uint8_t* rgba, size_t texels, const LdrPreset& p, float* rgbOut);

}  // namespace envbake
