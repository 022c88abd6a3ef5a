// encodePng (host/io/png_codec.h), written here from the PNG specification (W3C PNG, 2nd edition) because libpng can
// compress only through zlib: libdeflate, at the same level 6, compressed a glTF light's 36 faces 3 to 4 times
// faster than zlib (79-124 ms against 328-379 ms) and 1% smaller (docs/performance.md). The file is the signature,
// IHDR, a tEXt "Software" chunk, one IDAT holding the zlib stream of the filtered rows, and IEND; each chunk's CRC-32
// is libdeflate's. Each row takes the filter (None, Sub, Up, Average, Paeth) whose output bytes, read as signed,
// have the least sum of magnitudes: the heuristic the specification recommends and libpng applies.
#include <libdeflate.h>

#include <array>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "io/png_codec.h"

namespace envbake {

namespace {

using Bytes = std::vector<unsigned char>;

void putU32(Bytes& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(v >> s));
}

void putChunk(Bytes& out, const char type[4], const unsigned char* data, size_t size) {
  putU32(out, uint32_t(size));
  const size_t at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  putU32(out, uint32_t(libdeflate_crc32(0, out.data() + at, size + 4)));
}

unsigned char paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return static_cast<unsigned char>(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

// Row `row` (bpp bytes a pixel) filtered by `type` into out; prev is the row above (zeros for the first).
void filterRow(int type, const unsigned char* row, const unsigned char* prev, size_t n, int bpp, unsigned char* out) {
  for (size_t i = 0; i < n; ++i) {
    const int a = i >= size_t(bpp) ? row[i - bpp] : 0, b = prev[i], c = i >= size_t(bpp) ? prev[i - bpp] : 0;
    const int predicted = type == 0 ? 0 : type == 1 ? a : type == 2 ? b : type == 3 ? (a + b) / 2 : paeth(a, b, c);
    out[i] = static_cast<unsigned char>(row[i] - predicted);
  }
}

size_t signedMagnitude(const unsigned char* f, size_t n) {
  size_t s = 0;
  for (size_t i = 0; i < n; ++i) s += f[i] < 128 ? f[i] : 256 - f[i];
  return s;
}

// The filtered image: per row a filter byte, then the row filtered by the best of the five.
Bytes filterRows(const unsigned char* image, int height, size_t stride, int bpp) {
  Bytes out(size_t(height) * (stride + 1));
  const Bytes zeros(stride, 0);
  std::array<Bytes, 5> trial;
  for (Bytes& t : trial) t.resize(stride);
  for (int y = 0; y < height; ++y) {
    const unsigned char* row = image + size_t(y) * stride;
    const unsigned char* prev = y > 0 ? row - stride : zeros.data();
    int best = 0;
    size_t bestScore = SIZE_MAX;
    for (int type = 0; type < 5; ++type) {
      filterRow(type, row, prev, stride, bpp, trial[type].data());
      if (const size_t score = signedMagnitude(trial[type].data(), stride); score < bestScore) {
        bestScore = score;
        best = type;
      }
    }
    unsigned char* dst = &out[size_t(y) * (stride + 1)];
    dst[0] = static_cast<unsigned char>(best);
    std::copy(trial[best].begin(), trial[best].end(), dst + 1);
  }
  return out;
}

// The samples as PNG stores them: 8 bits as they are, 16 bits big-endian.
Bytes storedSamples(const void* samples, size_t count, int bitDepth) {
  if (bitDepth == 8) {
    const auto* p = static_cast<const unsigned char*>(samples);
    return Bytes(p, p + count);
  }
  const auto* w = static_cast<const uint16_t*>(samples);
  Bytes out(count * 2);
  for (size_t i = 0; i < count; ++i) {
    out[2 * i] = static_cast<unsigned char>(w[i] >> 8);
    out[2 * i + 1] = static_cast<unsigned char>(w[i]);
  }
  return out;
}

Bytes zlibStream(const std::string& path, const Bytes& data) {
  const std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> c(
      libdeflate_alloc_compressor(kPngCompressionLevel), libdeflate_free_compressor);
  if (!c) throw std::runtime_error(path + ": cannot encode: out of memory for the compressor");
  Bytes out(libdeflate_zlib_compress_bound(c.get(), data.size()));
  const size_t n = libdeflate_zlib_compress(c.get(), data.data(), data.size(), out.data(), out.size());
  if (n == 0) throw std::runtime_error(path + ": cannot encode: the compressed rows overflow their bound");
  out.resize(n);
  return out;
}

}  // namespace

std::vector<unsigned char> encodePng(const std::string& path, int width, int height, int channels, int bitDepth,
                                     const void* samples) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4 || (bitDepth != 8 && bitDepth != 16))
    throw std::runtime_error(path + ": cannot encode a " + std::to_string(width) + "x" + std::to_string(height) +
                             " PNG of " + std::to_string(channels) + " channels at " + std::to_string(bitDepth) +
                             " bits");
  const int bpp = channels * bitDepth / 8;
  const size_t stride = size_t(width) * bpp;
  if (stride + 1 > (size_t(1) << 31) / size_t(height))
    throw std::runtime_error(path + ": cannot encode: the image is too large for one PNG data chunk");
  const Bytes idat = zlibStream(path, filterRows(storedSamples(samples, size_t(width) * height * channels, bitDepth).data(),
                                                 height, stride, bpp));
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr unsigned char kColourType[4] = {0, 4, 2, 6};  // grey, grey + alpha, RGB, RGBA
  Bytes out(kSignature, kSignature + 8);
  Bytes ihdr;
  putU32(ihdr, uint32_t(width));
  putU32(ihdr, uint32_t(height));
  ihdr.insert(ihdr.end(), {static_cast<unsigned char>(bitDepth), kColourType[channels - 1], 0, 0, 0});
  putChunk(out, "IHDR", ihdr.data(), ihdr.size());
  static constexpr char kSoftware[] = "Software\0envbake";
  putChunk(out, "tEXt", reinterpret_cast<const unsigned char*>(kSoftware), sizeof kSoftware - 1);
  putChunk(out, "IDAT", idat.data(), idat.size());
  putChunk(out, "IEND", nullptr, 0);
  return out;
}

}  // namespace envbake
