// 8-bit PNG (for RGBM / RGBD bytes) and Radiance .hdr (RGBE) writers, atomically (host/io/png_codec.h,
// radiance_hdr_codec.h).
//
// The PNG stores the bytes exactly as given, alpha unassociated: for RGBM / RGBD the alpha byte is a multiplier,
// not coverage, and a texel with A = 1 keeps its RGB. No colour-space chunk is written: the bytes are an encoding,
// not sRGB colour.
//
// Radiance RGBE keeps a shared 8-bit exponent and three 8-bit mantissas: the channels come back within about
// 1/128 of the texel's largest channel. It holds no negative values and no Inf / NaN.
#pragma once
#include <cstdint>
#include <string>

namespace envbake {

// Writes width x height RGBA bytes (row 0 at the top) as an 8-bit PNG, byte for byte. Throws std::runtime_error
// naming the file on failure.
void writePngRgba8(const std::string& path, int width, int height, const uint8_t* rgba);

// The value Radiance RGBE stores for a texel, rounded to the nearest step of its shared exponent: with 2^(e-1) <=
// max channel < 2^e, every channel becomes a multiple of 2^(e-8). (The RGBE encoder truncates, which is
// biased low by up to one step, 0.78% of the max channel; writeRadianceHdr hands it values already on the grid.)
void rgbeRound(float rgb[3]);

// Writes width x height linear RGB floats (row 0 at the top) as Radiance RGBE (.hdr), each texel rounded by
// rgbeRound. Throws std::runtime_error
// naming the file and the texel when a value is not finite or negative, and naming the file on any I/O failure.
void writeRadianceHdr(const std::string& path, int width, int height, const float* rgb);

}  // namespace envbake
