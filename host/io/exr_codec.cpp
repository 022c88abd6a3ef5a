#include "io/exr_codec.h"

#include <IexBaseExc.h>
#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfThreading.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "io/exr_header_check.h"
#include "io/map_loader.h"
#include "io/exr_zip_encoder.h"

namespace envbake {

namespace {

// An OpenEXR output stream into a byte vector.
class MemoryStream : public Imf::OStream {
 public:
  MemoryStream(const std::string& name, std::vector<unsigned char>& bytes) : Imf::OStream(name.c_str()), bytes_(bytes) {}
  void write(const char c[], int n) override {
    if (at_ + size_t(n) > bytes_.size()) bytes_.resize(at_ + size_t(n));
    std::memcpy(bytes_.data() + at_, c, size_t(n));
    at_ += size_t(n);
  }
  uint64_t tellp() override { return at_; }
  void seekp(uint64_t pos) override { at_ = size_t(pos); }

 private:
  std::vector<unsigned char>& bytes_;
  size_t at_ = 0;
};

Imf::Compression compressionOf(ExrCompression c) {
  switch (c) {
    case ExrCompression::None: return Imf::NO_COMPRESSION;
    case ExrCompression::Rle: return Imf::RLE_COMPRESSION;
    case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
    case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
    case ExrCompression::Pxr24: return Imf::PXR24_COMPRESSION;
    case ExrCompression::B44: return Imf::B44_COMPRESSION;
    case ExrCompression::B44a: return Imf::B44A_COMPRESSION;
    case ExrCompression::Dwaa: return Imf::DWAA_COMPRESSION;
    case ExrCompression::Dwab: return Imf::DWAB_COMPRESSION;
  }
  return Imf::ZIP_COMPRESSION;
}

Imf::PixelType storedType(ExrSample s) {
  return s == ExrSample::Half ? Imf::HALF : s == ExrSample::Float ? Imf::FLOAT : Imf::UINT;
}

// R, G, B, A first (Y first when there is no R, G or B), then the rest in the file's order.
std::vector<std::string> readOrder(const Imf::ChannelList& list) {
  std::vector<std::string> all, first, rest;
  for (auto it = list.begin(); it != list.end(); ++it) all.push_back(it.name());
  const bool rgb = list.findChannel("R") || list.findChannel("G") || list.findChannel("B");
  for (const char* c : {"R", "G", "B", "A"})
    if (list.findChannel(c)) first.push_back(c);
  if (!rgb && list.findChannel("Y")) first.insert(first.begin(), "Y");
  for (const std::string& n : all)
    if (std::find(first.begin(), first.end(), n) == first.end()) rest.push_back(n);
  first.insert(first.end(), rest.begin(), rest.end());
  return first;
}

// Once per process: OpenEXR's threads, one per core, and its own refusal of data windows and tiles over envbake's
// input limit (its header check, before it sizes any table by them).
void configureOpenExr() {
  static std::once_flag once;
  std::call_once(once, [] {
    Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
    Imf::Header::setMaxImageSize(kMaxInputSide, kMaxInputSide);
    Imf::Header::setMaxTileSize(kMaxInputSide, kMaxInputSide);
  });
}

ExrEnvmap envmapOf(const Imf::Header& h) {
  if (!Imf::hasEnvmap(h)) return ExrEnvmap::None;
  return Imf::envmap(h) == Imf::ENVMAP_LATLONG ? ExrEnvmap::Latlong : ExrEnvmap::Cube;
}

[[noreturn]] void rethrow(const std::string& path, const char* what, const std::exception& e) {
  throw std::runtime_error(path + ": " + what + ": " + e.what());
}

// The opened file, its data window and what its header says (no pixels yet).
struct OpenedExr {
  std::unique_ptr<Imf::InputFile> file;
  Imath::Box2i window;
  ExrImage image;
};

// Opens the file and checks its declared size with checkSize, whose exceptions pass through as they are.
OpenedExr open(const std::string& path, const std::function<void(int, int)>& checkSize) {
  configureOpenExr();
  checkExrHeaders(path);
  OpenedExr o;
  try {
    o.file = std::make_unique<Imf::InputFile>(path.c_str());
  } catch (const Iex::BaseExc& e) {
    rethrow(path, "cannot read", e);
  }
  const Imf::Header& h = o.file->header();
  o.window = h.dataWindow();
  const int64_t w = int64_t(o.window.max.x) - o.window.min.x + 1, hh = int64_t(o.window.max.y) - o.window.min.y + 1;
  if (w < 1 || hh < 1 || w > INT32_MAX || hh > INT32_MAX)
    throw std::runtime_error(path + ": cannot read: its data window is " + std::to_string(w) + "x" + std::to_string(hh));
  if (checkSize) checkSize(int(w), int(hh));
  o.image.width = int(w), o.image.height = int(hh);
  o.image.names = readOrder(h.channels());
  if (o.image.names.empty()) throw std::runtime_error(path + ": cannot read: it has no channels");
  o.image.uint = h.channels().findChannel(o.image.names[0])->type == Imf::UINT;
  o.image.envmap = envmapOf(h);
  return o;
}

// Reads channels[k] into slot k of an interleaved buffer of `stride` samples a texel.
template <typename T>
void readInto(OpenedExr& o, const std::vector<std::string>& channels, size_t stride, T* base, Imf::PixelType type) {
  Imf::FrameBuffer fb;
  const size_t xs = sizeof(T) * stride, ys = xs * size_t(o.image.width);
  for (size_t k = 0; k < channels.size(); ++k)
    fb.insert(channels[k], Imf::Slice::Make(type, base + k, o.window, xs, ys));
  o.file->setFrameBuffer(fb);
  o.file->readPixels(o.window.min.y, o.window.max.y);
}

}  // namespace

bool isExr(const unsigned char* data, size_t size) {
  return size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
}

std::vector<unsigned char> encodeExr(const std::string& path, const ExrImageView& v) {
  return exrZipEncodes(v) ? encodeExrZip(v) : encodeExrThroughOpenExr(path, v);
}

std::vector<unsigned char> encodeExrThroughOpenExr(const std::string& path, const ExrImageView& v) {
  std::vector<unsigned char> bytes;
  try {
    Imf::Header header(v.width, v.height);
    header.compression() = compressionOf(v.compression);
    if (v.envmap != ExrEnvmap::None)
      Imf::addEnvmap(header, v.envmap == ExrEnvmap::Latlong ? Imf::ENVMAP_LATLONG : Imf::ENVMAP_CUBE);
    // OpenEXR writes each channel from samples of its own type: floats for half are converted here, rounded to
    // the nearest half (Imath's conversion).
    const size_t n = v.names.size(), samples = n * size_t(v.width) * v.height;
    std::vector<Imath::half> halves;
    if (v.sample == ExrSample::Half) {
      const float* f = static_cast<const float*>(v.data);
      halves.assign(f, f + samples);
    }
    const size_t size = v.sample == ExrSample::Half ? 2 : 4, xs = size * n, ys = xs * size_t(v.width);
    char* base = v.sample == ExrSample::Half ? reinterpret_cast<char*>(halves.data())
                                             : static_cast<char*>(const_cast<void*>(v.data));
    Imf::FrameBuffer fb;
    for (size_t k = 0; k < n; ++k) {
      header.channels().insert(v.names[k], Imf::Channel(storedType(v.sample)));
      fb.insert(v.names[k], Imf::Slice(storedType(v.sample), base + size * k, xs, ys));
    }
    MemoryStream stream(path, bytes);
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(fb);
    file.writePixels(v.height);
  } catch (const Iex::BaseExc& e) {
    rethrow(path, "cannot encode", e);
  }
  return bytes;
}

ExrImage readExr(const std::string& path) {
  OpenedExr o = open(path, {});
  const size_t n = o.image.names.size(), texels = size_t(o.image.width) * o.image.height;
  try {
    if (o.image.uint) o.image.u.assign(texels * n, 0), readInto(o, o.image.names, n, o.image.u.data(), Imf::UINT);
    else o.image.f.assign(texels * n, 0.0f), readInto(o, o.image.names, n, o.image.f.data(), Imf::FLOAT);
  } catch (const Iex::BaseExc& e) {
    rethrow(path, "cannot decode pixels", e);
  }
  return std::move(o.image);
}

ExrImage readExrRgb(const std::string& path, int& channels, const std::function<void(int, int)>& checkSize) {
  OpenedExr o = open(path, checkSize);
  channels = int(o.image.names.size());
  const size_t texels = size_t(o.image.width) * o.image.height;
  o.image.f.assign(texels * 3, 0.0f);
  try {
    if (channels >= 3) {
      readInto(o, {o.image.names[0], o.image.names[1], o.image.names[2]}, 3, o.image.f.data(), Imf::FLOAT);
    } else {
      readInto(o, {o.image.names[0]}, 3, o.image.f.data(), Imf::FLOAT);
      for (size_t t = 0; t < texels; ++t) o.image.f[3 * t + 1] = o.image.f[3 * t + 2] = o.image.f[3 * t];
    }
  } catch (const Iex::BaseExc& e) {
    rethrow(path, "cannot decode pixels", e);
  }
  return std::move(o.image);
}

}  // namespace envbake
