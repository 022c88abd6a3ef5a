#include "io/image_reader.h"

#include <stdexcept>

#include "io/exr_codec.h"
#include "io/file_reading.h"
#include "io/png_codec.h"
#include "io/radiance_hdr_codec.h"

namespace envbake {

namespace {

[[noreturn]] void wrongType(const std::string& path, const char* holds, const char* asked) {
  throw std::runtime_error(path + ": holds " + holds + " samples, not " + asked);
}

ImagePixels fromExr(const std::string& path, SampleRead type) {
  ExrImage e = readExr(path);
  ImagePixels p;
  p.width = e.width, p.height = e.height, p.channels = int(e.names.size());
  if (type == SampleRead::U8) wrongType(path, "OpenEXR", "8-bit");
  if (type == SampleRead::U32 && !e.uint) wrongType(path, "floating-point", "32-bit integer");
  if (type == SampleRead::U32) p.u32 = std::move(e.u);
  else if (e.uint) p.f.assign(e.u.begin(), e.u.end());
  else p.f = std::move(e.f);
  return p;
}

ImagePixels fromPng(const std::string& path, const std::string& bytes, SampleRead type) {
  const PngImage png = decodePng(path, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  if (type == SampleRead::U32) wrongType(path, "PNG", "32-bit integer");
  ImagePixels p;
  p.width = png.width, p.height = png.height, p.channels = png.channels;
  const size_t n = size_t(png.width) * png.height * png.channels;
  const bool wide = png.bit_depth == 16;
  if (type == SampleRead::U8) {
    p.bytes.resize(n);
    for (size_t i = 0; i < n; ++i) p.bytes[i] = wide ? uint8_t(png.words[i] >> 8) : png.bytes[i];
  } else {
    p.f.resize(n);
    for (size_t i = 0; i < n; ++i) p.f[i] = wide ? png.words[i] / 65535.0f : png.bytes[i] / 255.0f;
  }
  return p;
}

}  // namespace

ImagePixels readImagePixels(const std::string& path, SampleRead type) {
  if (const std::string why = unreadableReason(path); !why.empty()) throw std::runtime_error(path + ": cannot read: " + why);
  const auto head = fileHead(path);
  if (isExr(head.data(), head.size())) return fromExr(path, type);  // OpenEXR reads the file itself
  const std::string bytes = readFileBytes(path);
  if (isPng(head.data(), head.size())) return fromPng(path, bytes, type);
  if (!isRadianceHdr(head.data(), head.size()))
    throw std::runtime_error(path + ": cannot read: not an OpenEXR, PNG or Radiance file");
  if (type != SampleRead::Float) wrongType(path, "Radiance", "floating-point");
  RadianceImage h = decodeRadianceHdr(path, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  ImagePixels p;
  p.width = h.width, p.height = h.height, p.channels = 3;
  p.f = std::move(h.rgb);
  return p;
}

}  // namespace envbake
