// PNG in memory, byte for byte: decoding through libpng (png_codec.cpp), encoding by envbake's own writer, which
// compresses with libdeflate (png_encoder.cpp says why).
//
// Encoding stores exactly the samples given: 8 or 16 bits, 1 to 4 channels, alpha unassociated (RGBM / RGBD's
// alpha byte is a multiplier, not coverage), and no gAMA, sRGB or iCCP chunk, since the bytes are an encoding or
// data, not colour. A tEXt "Software" chunk names envbake; there is no time chunk, so a re-bake is byte-identical.
// Decoding expands palettes and low bit depths to 8 bits and keeps 16-bit samples as they are.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace envbake {

// The deflate level of the PNGs envbake writes: 6, zlib's default and what OpenImageIO wrote before. With zlib,
// level 3 took 60-130 ms less over a glTF light's 36 faces but made them 13% larger (docs/performance.md, "Starting
// without OpenImageIO"); libdeflate's level 6 is faster than zlib's level 3.
constexpr int kPngCompressionLevel = 6;

struct PngImage {
  int width = 0, height = 0, channels = 0, bit_depth = 8;
  std::vector<uint8_t> bytes;   // bit_depth 8: width * height * channels samples
  std::vector<uint16_t> words;  // bit_depth 16
  bool linear = false;          // a gAMA chunk of 1.0: the samples are linear, not sRGB
};

// True when data starts with the PNG signature.
bool isPng(const unsigned char* data, size_t size);
// The file's bytes for width x height samples (row 0 at the top, channels interleaved) of bitDepth 8 (uint8_t) or
// 16 (uint16_t). Throws std::runtime_error naming path (used only in errors).
std::vector<unsigned char> encodePng(const std::string& path, int width, int height, int channels, int bitDepth,
                                     const void* samples);
// Every channel of a PNG's first image. checkSize, when given, sees the declared width and height before anything
// is allocated and may throw. Throws std::runtime_error naming path and libpng's reason.
PngImage decodePng(const std::string& path, const unsigned char* data, size_t size,
                   const std::function<void(int width, int height)>& checkSize = {});

}  // namespace envbake
