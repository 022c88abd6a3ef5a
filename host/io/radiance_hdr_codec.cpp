#include "io/radiance_hdr_codec.h"

#include <stb/stb_image_write.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace envbake {

namespace {

void append(void* context, void* data, int size) {
  auto& out = *static_cast<std::vector<unsigned char>*>(context);
  const auto* p = static_cast<const unsigned char*>(data);
  out.insert(out.end(), p, p + size);
}

// The bytes still to decode; every read checks the end.
struct Cursor {
  const unsigned char* p;
  size_t left;
  bool take(unsigned char* out, size_t n) {
    if (n > left) return false;
    std::memcpy(out, p, n);
    p += n, left -= n;
    return true;
  }
};

using Rgbe = std::array<unsigned char, 4>;

// The next header line without its newline; false at the end of the data.
bool headerLine(Cursor& c, std::string& line) {
  line.clear();
  while (c.left > 0) {
    const char ch = char(*c.p++);
    --c.left;
    if (ch == '\n') {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
    if (line.size() > 4096) return false;
    line.push_back(ch);
  }
  return false;
}

// Reads the header and the resolution line: the image's width and height.
void readHeader(const std::string& path, Cursor& c, int& width, int& height) {
  std::string line;
  if (!headerLine(c, line) || line.rfind("#?", 0) != 0) throw std::runtime_error(path + ": cannot read: no #? line");
  while (true) {
    if (!headerLine(c, line)) throw std::runtime_error(path + ": cannot read: the header does not end");
    if (line.empty()) break;
    if (line.rfind("FORMAT=", 0) == 0 && line != "FORMAT=32-bit_rle_rgbe")
      throw RadianceLayoutError(path + ": " + line + " is not 32-bit_rle_rgbe");
  }
  if (!headerLine(c, line)) throw std::runtime_error(path + ": cannot read: no resolution line");
  char tail = 0;
  const int got = std::sscanf(line.c_str(), "-Y %d +X %d %c", &height, &width, &tail);
  if (got != 2)
    throw RadianceLayoutError(path + ": resolution line '" + line.substr(0, 40) + "' is not -Y height +X width");
  if (width < 1 || height < 1)
    throw std::runtime_error(path + ": cannot read: its resolution line declares " + std::to_string(width) + "x" +
                             std::to_string(height));
}

// A row of flat texels, with the old run-length form; `first` is the row's first texel, already read.
bool flatRow(Cursor& c, const Rgbe& first, Rgbe* row, int width) {
  int shift = 0;
  for (int x = 0; x < width;) {
    Rgbe t = first;
    if ((x > 0 || shift > 0) && !c.take(t.data(), 4)) return false;
    if (t[0] == 1 && t[1] == 1 && t[2] == 1) {  // repeat the texel before
      if (x == 0 || shift > 24) return false;
      const size_t n = size_t(t[3]) << shift;
      if (n > size_t(width - x)) return false;
      for (size_t k = 0; k < n; ++k, ++x) row[x] = row[x - 1];
      shift += 8;
      continue;
    }
    row[x++] = t;
    shift = 0;
  }
  return true;
}

// A row in the new run-length form: the four components one after the other, each in runs.
bool rleRow(Cursor& c, Rgbe* row, int width) {
  for (int ch = 0; ch < 4; ++ch)
    for (int x = 0; x < width;) {
      unsigned char n = 0, v = 0;
      if (!c.take(&n, 1) || n == 0) return false;
      const bool run = n > 128;
      const int count = run ? n - 128 : n;
      if (count > width - x) return false;
      if (run && !c.take(&v, 1)) return false;
      for (int k = 0; k < count; ++k, ++x) {
        if (!run && !c.take(&v, 1)) return false;
        row[x][size_t(ch)] = v;
      }
    }
  return true;
}

bool readRow(Cursor& c, Rgbe* row, int width) {
  Rgbe head{};
  if (!c.take(head.data(), 4)) return false;
  const bool rle = width >= 8 && width <= 0x7fff && head[0] == 2 && head[1] == 2 && !(head[2] & 0x80);
  if (!rle) return flatRow(c, head, row, width);
  if ((int(head[2]) << 8 | head[3]) != width) return false;
  return rleRow(c, row, width);
}

}  // namespace

bool isRadianceHdr(const unsigned char* data, size_t size) { return size >= 2 && data[0] == '#' && data[1] == '?'; }

std::vector<unsigned char> encodeRadianceHdr(const std::string& path, int width, int height, const float* rgb) {
  std::vector<unsigned char> bytes;
  if (!stbi_write_hdr_to_func(append, &bytes, width, height, 3, rgb))
    throw std::runtime_error(path + ": cannot encode a " + std::to_string(width) + "x" + std::to_string(height) +
                             " Radiance image");
  return bytes;
}

RadianceImage decodeRadianceHdr(const std::string& path, const unsigned char* data, size_t size,
                                const std::function<void(int, int)>& checkSize) {
  Cursor c{data, size};
  RadianceImage img;
  readHeader(path, c, img.width, img.height);
  if (checkSize) checkSize(img.width, img.height);
  img.rgb.resize(size_t(img.width) * img.height * 3);
  std::vector<Rgbe> row(size_t(img.width));
  for (int y = 0; y < img.height; ++y) {
    if (!readRow(c, row.data(), img.width))
      throw std::runtime_error(path + ": cannot decode pixels: row " + std::to_string(y) + " of " +
                               std::to_string(img.height) + (c.left == 0 ? " is cut short" : " is malformed"));
    float* out = &img.rgb[size_t(y) * img.width * 3];
    for (const Rgbe& t : row) {
      const float f = t[3] ? std::ldexp(1.0f, int(t[3]) - 136) : 0.0f;
      for (int k = 0; k < 3; ++k) *out++ = float(t[size_t(k)]) * f;
    }
  }
  return img;
}

}  // namespace envbake
