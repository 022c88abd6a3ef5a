#include "io/exr_zip_encoder.h"

#include <Imath/half.h>
#include <libdeflate.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numeric>
#include <string>

namespace envbake {

namespace {

using Bytes = std::vector<unsigned char>;

// libdeflate's level: 1 for images of 256 x 256 texels and more, where the time goes (a baked level-0 face comes out
// a little smaller than through OpenEXR, zlib at its default level 4, in a third to a half of the time:
// docs/performance.md), and 6 for smaller ones, which it compresses about 4% smaller than level 1 at a cost of
// microseconds.
int zipLevel(const ExrImageView& v) { return int64_t(v.width) * v.height >= 256 * 256 ? 1 : 6; }

void append(Bytes& out, const void* data, size_t size) {
  const size_t at = out.size();
  out.resize(at + size);
  if (size) std::memcpy(out.data() + at, data, size);
}

template <typename T>
void put(Bytes& out, T v) {  // little-endian, as every OpenEXR field is
  append(out, &v, sizeof(T));
}

void putString(Bytes& out, const std::string& s) { append(out, s.c_str(), s.size() + 1); }

// One header attribute: its name, type name, size and value.
void putAttribute(Bytes& out, const std::string& name, const std::string& type, const Bytes& value) {
  putString(out, name);
  putString(out, type);
  put(out, int32_t(value.size()));
  append(out, value.data(), value.size());
}

template <typename... T>
Bytes fields(T... v) {
  Bytes b;
  (put(b, v), ...);
  return b;
}

// The channel order in the file: by name, as OpenEXR sorts them.
std::vector<size_t> fileOrder(const ExrImageView& v) {
  std::vector<size_t> order(v.names.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v.names[a] < v.names[b]; });
  return order;
}

Bytes header(const ExrImageView& v, const std::vector<size_t>& order) {
  const int32_t pixelType = v.sample == ExrSample::Half ? 1 : 2;  // HALF, FLOAT
  Bytes out, channels;
  for (size_t k : order) {
    putString(channels, v.names[k]);
    put(channels, pixelType);
    put(channels, uint32_t(0));  // pLinear and three reserved bytes
    put(channels, int32_t(1));   // xSampling
    put(channels, int32_t(1));   // ySampling
  }
  channels.push_back(0);
  const Bytes window = fields(int32_t(0), int32_t(0), int32_t(v.width - 1), int32_t(v.height - 1));
  putAttribute(out, "channels", "chlist", channels);
  putAttribute(out, "compression", "compression", {uint8_t(v.compression == ExrCompression::Zips ? 2 : 3)});
  putAttribute(out, "dataWindow", "box2i", window);
  putAttribute(out, "displayWindow", "box2i", window);
  if (v.envmap != ExrEnvmap::None)
    putAttribute(out, "envmap", "envmap", {uint8_t(v.envmap == ExrEnvmap::Latlong ? 0 : 1)});
  putAttribute(out, "lineOrder", "lineOrder", {uint8_t(0)});  // INCREASING_Y
  putAttribute(out, "pixelAspectRatio", "float", fields(1.0f));
  putAttribute(out, "screenWindowCenter", "v2f", fields(0.0f, 0.0f));
  putAttribute(out, "screenWindowWidth", "float", fields(1.0f));
  out.push_back(0);
  return out;
}

// Lines [y0, y1) as OpenEXR lays them out uncompressed: per line, each channel's samples in the file's order.
Bytes rawLines(const ExrImageView& v, const std::vector<size_t>& order, int y0, int y1) {
  const size_t n = v.names.size(), size = v.sample == ExrSample::Half ? 2 : 4;
  Bytes raw(size_t(y1 - y0) * v.width * n * size);
  const float* f = static_cast<const float*>(v.data);
  unsigned char* p = raw.data();
  for (int y = y0; y < y1; ++y)
    for (size_t k : order)
      for (int x = 0; x < v.width; ++x, p += size) {
        const float value = f[(size_t(y) * v.width + x) * n + k];
        if (v.sample == ExrSample::Half) {
          const uint16_t bits = Imath::half(value).bits();
          std::memcpy(p, &bits, 2);
        } else {
          std::memcpy(p, &value, 4);
        }
      }
  return raw;
}

// OpenEXR's ZIP preprocessing: even bytes then odd bytes, then each byte as its difference from the one before.
Bytes predicted(const Bytes& raw) {
  Bytes t(raw.size());
  const size_t half = (raw.size() + 1) / 2;
  for (size_t i = 0; i < raw.size(); ++i) t[(i & 1) ? half + i / 2 : i / 2] = raw[i];
  for (size_t i = t.size(); i-- > 1;) t[i] = static_cast<unsigned char>(int(t[i]) - int(t[i - 1]) + 128);
  return t;
}

Bytes chunkData(libdeflate_compressor* c, const Bytes& raw) {
  const Bytes t = predicted(raw);
  Bytes out(libdeflate_zlib_compress_bound(c, t.size()));
  const size_t n = libdeflate_zlib_compress(c, t.data(), t.size(), out.data(), out.size());
  if (n == 0 || n >= raw.size()) return raw;
  out.resize(n);
  return out;
}

}  // namespace

bool exrZipEncodes(const ExrImageView& v) {
  return (v.compression == ExrCompression::Zip || v.compression == ExrCompression::Zips) &&
         (v.sample == ExrSample::Half || v.sample == ExrSample::Float) && v.width > 0 && v.height > 0 &&
         !v.names.empty();
}

std::vector<unsigned char> encodeExrZip(const ExrImageView& v) {
  const std::vector<size_t> order = fileOrder(v);
  const int lines = v.compression == ExrCompression::Zips ? 1 : 16;
  const int chunks = (v.height + lines - 1) / lines;
  const std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> c(
      libdeflate_alloc_compressor(zipLevel(v)), libdeflate_free_compressor);
  Bytes out;
  put(out, uint32_t(20000630));  // the magic number, 76 2f 31 01
  put(out, uint32_t(2));         // version 2, single-part scanline
  const Bytes h = header(v, order);
  append(out, h.data(), h.size());
  const size_t table = out.size();
  out.resize(table + size_t(chunks) * 8);
  for (int k = 0; k < chunks; ++k) {
    const uint64_t at = out.size();
    std::memcpy(out.data() + table + size_t(k) * 8, &at, 8);
    const int y0 = k * lines, y1 = std::min(v.height, y0 + lines);
    const Bytes data = chunkData(c.get(), rawLines(v, order, y0, y1));
    put(out, int32_t(y0));
    put(out, int32_t(data.size()));
    append(out, data.data(), data.size());
  }
  return out;
}

}  // namespace envbake
