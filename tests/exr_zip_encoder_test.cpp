// host/io/exr_zip_encoder.cpp: ZIP and ZIPS OpenEXR files read back by OpenEXR and by OpenImageIO to the bit, their
// layout checked by a reader written here from the OpenEXR file layout specification.
#include <gtest/gtest.h>

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <libdeflate.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "io/exr_codec.h"
#include "io/exr_zip_encoder.h"
#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

using Bytes = std::vector<unsigned char>;

// Smooth HDR texels with a bright patch, a value above the half maximum and a negative one.
std::vector<float> madeImage(int w, int h, int channels) {
  std::vector<float> v(size_t(w) * h * channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c)
        v[(size_t(y) * w + x) * channels + c] = 0.3f + 0.1f * c + 2.0f * std::sin(0.2f * x) * std::cos(0.1f * y);
  v[0] = 1e5f;
  if (v.size() > 4) v[4] = -3.5f;
  return v;
}

ExrImageView view(const std::vector<float>& data, int w, int h, std::vector<std::string> names, ExrSample s,
                  ExrCompression c, ExrEnvmap e = ExrEnvmap::None) {
  ExrImageView v;
  v.width = w, v.height = h, v.names = std::move(names), v.sample = s, v.data = data.data(), v.compression = c;
  v.envmap = e;
  return v;
}

fs::path writeBytes(const std::string& name, const Bytes& bytes) {
  static const fs::path dir = test::scratchFolder("exr_zip");
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return p;
}

// What a reader must find: each value as stored (rounded to half, or as it is).
float stored(float v, ExrSample s) { return s == ExrSample::Half ? float(Imath::half(v)) : v; }

// The spec's layout, read by hand: magic, version, the attribute names in order, the offset table, and each chunk's
// line number and data; a chunk decompressed (zlib, then the predictor and the byte split undone) where smaller
// than raw. Returns the chunks' raw bytes, concatenated.
struct Layout {
  uint32_t version = 0;
  std::vector<std::string> attributes;
  std::vector<int32_t> chunkLines;
  Bytes raw;
};

template <typename T>
T get(const Bytes& b, size_t& at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

std::string getString(const Bytes& b, size_t& at) {
  std::string s(reinterpret_cast<const char*>(b.data() + at));
  at += s.size() + 1;
  return s;
}

Bytes unpredict(const Bytes& zipped, size_t rawSize) {
  Bytes t(rawSize), raw(rawSize);
  size_t got = 0;
  libdeflate_decompressor* d = libdeflate_alloc_decompressor();
  EXPECT_EQ(libdeflate_zlib_decompress(d, zipped.data(), zipped.size(), t.data(), t.size(), &got), LIBDEFLATE_SUCCESS);
  libdeflate_free_decompressor(d);
  EXPECT_EQ(got, rawSize);
  for (size_t i = 1; i < t.size(); ++i) t[i] = static_cast<unsigned char>(int(t[i - 1]) + int(t[i]) - 128);
  const size_t half = (rawSize + 1) / 2;
  for (size_t i = 0; i < rawSize; ++i) raw[i] = t[(i & 1) ? half + i / 2 : i / 2];
  return raw;
}

Layout readLayout(const Bytes& b, int height, int linesPerChunk, size_t lineBytes) {
  Layout l;
  size_t at = 0;
  EXPECT_EQ(get<uint32_t>(b, at), 20000630u);
  l.version = get<uint32_t>(b, at);
  for (std::string name; !(name = getString(b, at)).empty();) {
    l.attributes.push_back(name);
    getString(b, at);  // the type
    at += size_t(get<int32_t>(b, at));
  }
  const int chunks = (height + linesPerChunk - 1) / linesPerChunk;
  std::vector<uint64_t> offsets;
  for (int k = 0; k < chunks; ++k) offsets.push_back(get<uint64_t>(b, at));
  for (int k = 0; k < chunks; ++k) {
    EXPECT_EQ(offsets[k], at) << "chunk " << k << " follows the one before";
    l.chunkLines.push_back(get<int32_t>(b, at));
    const size_t size = size_t(get<int32_t>(b, at));
    const size_t rawSize = size_t(std::min(linesPerChunk, height - k * linesPerChunk)) * lineBytes;
    Bytes data(b.begin() + long(at), b.begin() + long(at + size));
    at += size;
    const Bytes raw = size < rawSize ? unpredict(data, rawSize) : data;
    EXPECT_EQ(raw.size(), rawSize);
    l.raw.insert(l.raw.end(), raw.begin(), raw.end());
  }
  EXPECT_EQ(at, b.size()) << "nothing after the last chunk";
  return l;
}

}  // namespace

TEST(ExrZipEncoder, OpenExrAndOpenImageIoReadEveryValueBack) {
  struct Case {
    int w, h;
    std::vector<std::string> names;
  };
  const Case cases[] = {{1, 1, {"R", "G", "B"}}, {7, 3, {"R", "G", "B"}}, {33, 17, {"Y"}}, {64, 40, {"R", "G", "B", "A"}}};
  for (const Case& c : cases)
    for (ExrSample s : {ExrSample::Half, ExrSample::Float})
      for (ExrCompression comp : {ExrCompression::Zip, ExrCompression::Zips}) {
        const int n = int(c.names.size());
        const std::vector<float> data = madeImage(c.w, c.h, n);
        const ExrImageView v = view(data, c.w, c.h, c.names, s, comp, ExrEnvmap::Latlong);
        ASSERT_TRUE(exrZipEncodes(v));
        const fs::path p = writeBytes("image.exr", encodeExr("image.exr", v));
        const std::string what = std::to_string(c.w) + "x" + std::to_string(c.h) + " " + c.names[0] +
                                 (s == ExrSample::Half ? " half " : " float ") +
                                 (comp == ExrCompression::Zip ? "zip" : "zips");
        const ExrImage back = readExr(p.string());
        ASSERT_EQ(back.width, c.w) << what;
        ASSERT_EQ(back.names, c.names) << what;
        EXPECT_EQ(back.envmap, ExrEnvmap::Latlong) << what;
        for (size_t t = 0; t < data.size(); ++t) ASSERT_EQ(back.f[t], stored(data[t], s)) << what << " value " << t;
        auto in = OIIO::ImageInput::open(p.string());
        ASSERT_TRUE(in) << OIIO::geterror();
        EXPECT_EQ(in->spec().get_string_attribute("compression"), comp == ExrCompression::Zip ? "zip" : "zips");
        std::vector<float> px(data.size());
        in->read_image(0, 0, 0, n, OIIO::TypeDesc::FLOAT, px.data());
        for (size_t t = 0; t < data.size(); ++t) ASSERT_EQ(px[t], stored(data[t], s)) << what << " value " << t;
      }
}

TEST(ExrZipEncoder, TheLayoutIsTheSpecificationsAndLinesAreStoredAsOpenExrLaysThemOut) {
  const int w = 5, h = 35;  // three chunks of 16, 16 and 3 lines
  const std::vector<float> data = madeImage(w, h, 3);
  const Bytes bytes = encodeExr("x.exr", view(data, w, h, {"R", "G", "B"}, ExrSample::Half, ExrCompression::Zip));
  const Layout l = readLayout(bytes, h, 16, size_t(w) * 3 * 2);
  EXPECT_EQ(l.version, 2u);
  EXPECT_EQ(l.attributes, (std::vector<std::string>{"channels", "compression", "dataWindow", "displayWindow",
                                                    "lineOrder", "pixelAspectRatio", "screenWindowCenter",
                                                    "screenWindowWidth"}));
  EXPECT_EQ(l.chunkLines, (std::vector<int32_t>{0, 16, 32}));
  // Line by line, channel by channel in name order (B, G, R), each sample a little-endian half.
  size_t at = 0;
  for (int y = 0; y < h; ++y)
    for (int c : {2, 1, 0})
      for (int x = 0; x < w; ++x, at += 2) {
        uint16_t bits;
        std::memcpy(&bits, l.raw.data() + at, 2);
        ASSERT_EQ(bits, Imath::half(data[(size_t(y) * w + x) * 3 + c]).bits()) << y << " " << c << " " << x;
      }
}

TEST(ExrZipEncoder, NoiseThatDoesNotCompressIsStoredRawAndStillReads) {
  const int w = 64, h = 16;
  std::vector<float> data(size_t(w) * h * 3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1e4f, 1e4f);
  for (float& v : data) v = u(rng);
  const Bytes bytes = encodeExr("noise.exr", view(data, w, h, {"R", "G", "B"}, ExrSample::Float, ExrCompression::Zip));
  const Layout l = readLayout(bytes, h, 16, size_t(w) * 3 * 4);
  ASSERT_EQ(l.chunkLines.size(), 1u);
  const ExrImage back = readExr(writeBytes("noise.exr", bytes).string());
  EXPECT_EQ(back.f, data);
}

TEST(ExrZipEncoder, AsSmallAsOpenExrsOwnZipAndTheSamePixels) {
  const int n = 128;
  const std::vector<float> data = madeImage(n, n, 3);
  const ExrImageView v = view(data, n, n, {"R", "G", "B"}, ExrSample::Half, ExrCompression::Zip, ExrEnvmap::Cube);
  const Bytes ours = encodeExr("a.exr", v), theirs = encodeExrThroughOpenExr("b.exr", v);
  std::printf("[ measured ] %dx%d half RGB ZIP: %zu bytes here, %zu through OpenEXR\n", n, n, ours.size(),
              theirs.size());
  EXPECT_LE(ours.size(), theirs.size() * 102 / 100);
  const ExrImage a = readExr(writeBytes("a.exr", ours).string()), b = readExr(writeBytes("b.exr", theirs).string());
  EXPECT_EQ(a.f, b.f);
  EXPECT_EQ(a.envmap, ExrEnvmap::Cube);
}
