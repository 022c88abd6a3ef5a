#include "io/png_codec.h"

#include "io/map_loader.h"

#include <png.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace envbake {

namespace {

// libpng reports errors through a callback that must not return: it records the message and jumps back to the
// setjmp in readHeader / decodeRows, whose frames hold nothing that needs destroying.
struct PngState {
  std::string error;
  const unsigned char* in = nullptr;
  size_t size = 0, at = 0;
};

PngState& state(png_structp png) { return *static_cast<PngState*>(png_get_error_ptr(png)); }

void onError(png_structp png, png_const_charp message) {
  state(png).error = message ? message : "libpng error";
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

void onRead(png_structp png, png_bytep data, png_size_t n) {
  PngState& s = state(png);
  if (n > s.size - s.at) png_error(png, "the file ends early");
  std::memcpy(data, s.in + s.at, n);
  s.at += n;
}

bool readHeader(png_structp png, png_infop info, PngImage& img) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  const int type = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (depth == 16) png_set_swap(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  img.width = int(png_get_image_width(png, info));
  img.height = int(png_get_image_height(png, info));
  img.channels = png_get_channels(png, info);
  img.bit_depth = png_get_bit_depth(png, info);
  double gamma = 0;
  img.linear = png_get_gAMA(png, info, &gamma) && gamma > 0.99 && gamma < 1.01;
  return true;
}

bool decodeRows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

// The chunks' declared lengths against the bytes there are (PNG spec, section 5.3: length, type, data, CRC), before
// libpng, which allocates a chunk's declared length before it reads it: "" when every chunk up to IEND fits.
std::string chunkOverrun(const unsigned char* data, size_t size) {
  for (size_t p = 8; p + 12 <= size;) {
    const uint32_t length = uint32_t(data[p]) << 24 | uint32_t(data[p + 1]) << 16 | uint32_t(data[p + 2]) << 8 | data[p + 3];
    const std::string type(reinterpret_cast<const char*>(data + p + 4), 4);
    if (length > size - p - 12)
      return "chunk '" + type + "' declares " + std::to_string(length) + " bytes, and " +
             std::to_string(size - p - 12) + " are left";
    if (type == "IEND") break;
    p += 12 + size_t(length);
  }
  return "";
}

std::vector<png_bytep> rowPointers(unsigned char* base, int height, size_t stride) {
  std::vector<png_bytep> rows(static_cast<size_t>(height), nullptr);
  for (int y = 0; y < height; ++y) rows[size_t(y)] = base + size_t(y) * stride;
  return rows;
}

}  // namespace

bool isPng(const unsigned char* data, size_t size) { return size >= 8 && png_sig_cmp(data, 0, 8) == 0; }

PngImage decodePng(const std::string& path, const unsigned char* data, size_t size,
                   const std::function<void(int, int)>& checkSize) {
  if (!isPng(data, size)) throw std::runtime_error(path + ": cannot decode: not a PNG file");
  if (const std::string overrun = chunkOverrun(data, size); !overrun.empty())
    throw std::runtime_error(path + ": cannot decode: " + overrun);
  PngState s;
  s.in = data, s.size = size, s.at = 8;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error(path + ": cannot decode: libpng is out of memory");
  }
  png_set_read_fn(png, nullptr, onRead);
  png_set_sig_bytes(png, 8);
  // libpng's own bounds, which its defaults leave open: what an ancillary chunk inflates to at most the file's size
  // or 16 MiB, at most 1000 such chunks, and no side over envbake's input limit.
  png_set_chunk_malloc_max(png, std::max<png_alloc_size_t>(size, png_alloc_size_t(16) << 20));
  png_set_chunk_cache_max(png, 1000);
  png_set_user_limits(png, kMaxInputSide, kMaxInputSide);
  PngImage img;
  bool ok = readHeader(png, info, img);
  if (ok && checkSize) {
    try {
      checkSize(img.width, img.height);
    } catch (...) {
      png_destroy_read_struct(&png, &info, nullptr);
      throw;
    }
  }
  if (ok) {
    const size_t samples = size_t(img.width) * img.height * img.channels;
    unsigned char* base = nullptr;
    if (img.bit_depth == 16) img.words.resize(samples), base = reinterpret_cast<unsigned char*>(img.words.data());
    else img.bytes.resize(samples), base = img.bytes.data();
    std::vector<png_bytep> rows = rowPointers(base, img.height, size_t(img.width) * img.channels * (img.bit_depth / 8));
    ok = decodeRows(png, info, rows.data());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) throw std::runtime_error(path + ": cannot decode: " + s.error);
  return img;
}

}  // namespace envbake
